// Legacy VTK snapshots (io/vtk.hpp): written in ASCII and binary, then re-read by an independent
// minimal reader that follows the legacy format description (header, dataset, typed arrays; binary
// arrays are big-endian), and checked for structure and values.
#include <fluidbed/io/json.hpp>
#include <fluidbed/io/vtk.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace fluidbed;
using namespace fluidbed::io;

namespace {

struct Array {
  std::string type;
  int components = 1;
  std::vector<double> values;
};

struct Dataset {
  std::string version, title, encoding, kind;
  std::vector<double> points;
  std::vector<double> vertices;
  long dims[3] = {0, 0, 0};
  double origin[3] = {0, 0, 0}, spacing[3] = {0, 0, 0};
  long point_count = -1, cell_count = -1;
  std::map<std::string, Array> point_data, cell_data;
};

class Reader {
 public:
  explicit Reader(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.good());
    std::ostringstream s;
    s << in.rdbuf();
    bytes_ = s.str();
  }
  Dataset read() {
    Dataset d;
    d.version = line();
    d.title = line();
    d.encoding = line();
    binary_ = d.encoding == "BINARY";
    REQUIRE((binary_ || d.encoding == "ASCII"));
    std::map<std::string, Array>* attributes = nullptr;
    long attribute_count = 0;
    while (pos_ < bytes_.size()) {
      std::istringstream words(line());
      std::string key;
      if (!(words >> key)) continue;
      if (key == "DATASET") {
        words >> d.kind;
      } else if (key == "POINTS") {
        long n;
        std::string type;
        words >> n >> type;
        d.points = values(type, 3 * n);
      } else if (key == "VERTICES") {
        long cells, size;
        words >> cells >> size;
        d.vertices = values("int", size);
      } else if (key == "DIMENSIONS") {
        words >> d.dims[0] >> d.dims[1] >> d.dims[2];
      } else if (key == "ORIGIN") {
        words >> d.origin[0] >> d.origin[1] >> d.origin[2];
      } else if (key == "SPACING") {
        words >> d.spacing[0] >> d.spacing[1] >> d.spacing[2];
      } else if (key == "POINT_DATA" || key == "CELL_DATA") {
        words >> attribute_count;
        (key == "POINT_DATA" ? d.point_count : d.cell_count) = attribute_count;
        attributes = key == "POINT_DATA" ? &d.point_data : &d.cell_data;
      } else if (key == "SCALARS" || key == "VECTORS") {
        REQUIRE(attributes != nullptr);
        Array a;
        std::string name;
        words >> name >> a.type;
        a.components = key == "VECTORS" ? 3 : 1;
        if (key == "SCALARS") {
          int nc = 1;
          if (words >> nc) a.components = nc;
          std::istringstream lookup(line());
          std::string word, table;
          lookup >> word >> table;
          REQUIRE(word == "LOOKUP_TABLE");
        }
        a.values = values(a.type, attribute_count * a.components);
        (*attributes)[name] = a;
      } else {
        FAIL("unexpected keyword " << key);
      }
    }
    return d;
  }

 private:
  std::string line() {
    const auto end = bytes_.find('\n', pos_);
    REQUIRE(end != std::string::npos);
    std::string l = bytes_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return l;
  }
  std::vector<double> values(const std::string& type, long n) {
    std::vector<double> out;
    if (!binary_) {
      // ASCII: whitespace-separated tokens, possibly over several lines.
      while (long(out.size()) < n) {
        std::istringstream words(line());
        double v;
        while (words >> v) out.push_back(v);
      }
      REQUIRE(long(out.size()) == n);
      return out;
    }
    const std::size_t width = type == "double" ? 8 : (type == "int" ? 4 : 0);
    REQUIRE(width > 0);
    REQUIRE(pos_ + width * std::size_t(n) <= bytes_.size());
    for (long i = 0; i < n; ++i) {
      unsigned char b[8];
      for (std::size_t k = 0; k < width; ++k) b[k] = static_cast<unsigned char>(bytes_[pos_ + width * std::size_t(i) + k]);
      std::uint64_t bits = 0;
      for (std::size_t k = 0; k < width; ++k) bits = (bits << 8) | b[k];  // big-endian
      if (width == 8) {
        double v;
        std::memcpy(&v, &bits, 8);
        out.push_back(v);
      } else {
        const std::uint32_t u = static_cast<std::uint32_t>(bits);
        std::int32_t v;
        std::memcpy(&v, &u, 4);
        out.push_back(v);
      }
    }
    pos_ += width * std::size_t(n);
    if (pos_ < bytes_.size() && bytes_[pos_] == '\n') ++pos_;
    return out;
  }
  std::string bytes_;
  std::size_t pos_ = 0;
  bool binary_ = false;
};

std::string scratch(const std::string& name) { return std::string(FLUIDBED_BINARY_DIR) + "/io_test_" + name; }

}  // namespace

TEST_CASE("particles are written as VTK points with fields", "[io][vtk]") {
  particles::ParticleStore store;
  store.resize(5);
  for (Index i = 0; i < 5; ++i) {
    store.set_sphere(i, Vec3(1e-4 * i, 2e-3 + 1.0 / 3.0 * 1e-3 * i, -5e-4), 75e-6 * (1.0 + 0.01 * i), 1000.0);
    store.velocity.col(i) = Vec3(0.1 * i, -0.2, 1e-9 * i);
    store.angular_velocity.col(i) = Vec3(0.0, 10.0 * i, 0.0);
  }
  store.permute({4, 2, 0, 1, 3});  // ids no longer 0..4 in order
  ArrayX contacts(5);
  contacts << 3, 0, 1, 6, 2;
  for (VtkEncoding encoding : {VtkEncoding::Ascii, VtkEncoding::Binary}) {
    const bool ascii = encoding == VtkEncoding::Ascii;
    const std::string path = scratch(ascii ? "particles_ascii.vtk" : "particles_binary.vtk");
    write_vtk_particles(path, store, encoding, {scalar_field("contacts", contacts)}, "step 42");
    const Dataset d = Reader(path).read();
    CHECK(d.version == "# vtk DataFile Version 3.0");
    CHECK(d.title == "step 42");
    CHECK(d.kind == "POLYDATA");
    REQUIRE(d.points.size() == 15);
    for (Index i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) CHECK(d.points[std::size_t(3 * i + k)] == store.position(k, i));  // exact
    REQUIRE(d.vertices.size() == 10);
    for (int i = 0; i < 5; ++i) CHECK((d.vertices[2 * i] == 1 && d.vertices[2 * i + 1] == i));
    CHECK(d.point_count == 5);
    REQUIRE(d.point_data.count("radius"));
    REQUIRE(d.point_data.count("velocity"));
    REQUIRE(d.point_data.count("angular_velocity"));
    REQUIRE(d.point_data.count("id"));
    REQUIRE(d.point_data.count("contacts"));
    CHECK(d.point_data.at("id").type == "int");
    CHECK(d.point_data.at("velocity").components == 3);
    for (Index i = 0; i < 5; ++i) {
      CHECK(d.point_data.at("radius").values[std::size_t(i)] == store.radius(i));
      CHECK(d.point_data.at("id").values[std::size_t(i)] == double(store.id[std::size_t(i)]));
      CHECK(d.point_data.at("contacts").values[std::size_t(i)] == contacts(i));
      for (int k = 0; k < 3; ++k) CHECK(d.point_data.at("velocity").values[std::size_t(3 * i + k)] == store.velocity(k, i));
    }
  }
}

TEST_CASE("the gas grid is written as STRUCTURED_POINTS with cell fields", "[io][vtk]") {
  fluid::Grid grid;
  grid.cells = {12, 7, 1};
  grid.origin = Vec3(0.0, -0.6e-3, 0.0);
  grid.spacing = Vec3(0.45e-3, 0.6e-3, 1.25e-3);
  const Index n = grid.cell_count();
  ArrayX p(n), eps(n);
  Matrix3X u(3, n);
  for (Index k = 0; k < n; ++k) {
    const auto ijk = grid.triple(k);
    p(k) = 96695.0 + 10.0 * double(ijk[1]) + 0.1 * double(ijk[0]);
    eps(k) = 0.4 + 0.001 * double(k);
    u.col(k) = Vec3(1e-3 * double(ijk[0]), 0.0094, 0.0);
  }
  for (VtkEncoding encoding : {VtkEncoding::Ascii, VtkEncoding::Binary}) {
    const std::string path = scratch(encoding == VtkEncoding::Ascii ? "gas_ascii.vtk" : "gas_binary.vtk");
    write_vtk_grid(path, grid, {scalar_field("p", p), scalar_field("eps", eps), vector_field("u", u)}, encoding);
    const Dataset d = Reader(path).read();
    CHECK(d.kind == "STRUCTURED_POINTS");
    CHECK((d.dims[0] == 13 && d.dims[1] == 8 && d.dims[2] == 2));  // points = cells + 1 per axis
    CHECK(d.origin[1] == -0.6e-3);
    CHECK(d.spacing[0] == 0.45e-3);
    CHECK(d.spacing[2] == 1.25e-3);
    CHECK(d.cell_count == n);
    // VTK's cell order is x fastest, then y, then z: cell (i, j, k) is entry i + nx (j + ny k) = grid.linear.
    const Index probe = grid.linear(5, 3, 0);
    CHECK(d.cell_data.at("p").values[std::size_t(probe)] == 96695.0 + 30.0 + 0.5);
    CHECK(d.cell_data.at("u").values[std::size_t(3 * probe)] == 5e-3);
    for (Index k = 0; k < n; ++k) CHECK(d.cell_data.at("eps").values[std::size_t(k)] == eps(k));
  }
}

TEST_CASE("VTK writers reject bad fields and list a time series", "[io][vtk]") {
  Matrix3X points = Matrix3X::Zero(3, 4);
  ArrayX short_field = ArrayX::Zero(3);
  CHECK_THROWS_AS(write_vtk_points(scratch("bad.vtk"), points, {scalar_field("r", short_field)}), VtkError);
  ArrayX ok = ArrayX::Zero(4);
  CHECK_THROWS_AS(write_vtk_points(scratch("bad.vtk"), points, {scalar_field("has space", ok)}), VtkError);
  CHECK_THROWS_AS(write_vtk_points("/nonexistent_dir/x.vtk", points, {}), VtkError);
  const std::vector<Index> huge{Index(1) << 40, 0, 0, 0};
  CHECK_THROWS_AS(write_vtk_points(scratch("bad.vtk"), points, {integer_field("id", huge)}), VtkError);

  const std::string series = scratch("particles.vtk.series");
  write_vtk_series(series, {{"particles_000.vtk", 0.0}, {"particles_001.vtk", 1.3e-3}});
  const Json s = read_json(series);
  CHECK(s["file-series-version"].as_string() == "1.0");
  REQUIRE(s["files"].size() == 2);
  CHECK(s["files"][1]["name"].as_string() == "particles_001.vtk");
  CHECK(s["files"][1]["time"].as_number() == 1.3e-3);
}
