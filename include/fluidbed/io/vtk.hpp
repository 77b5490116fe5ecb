// ParaView-readable snapshots in the legacy VTK format (version 3.0, ASCII or big-endian
// binary): particles as POLYDATA points (one vertex cell each) with point fields
// (radius, velocity, id, ...), and the gas grid as STRUCTURED_POINTS with cell fields
// (p, rho, eps, u, ...) in the grid's x-fastest cell order. A `.vtk.series` file (JSON:
// {"file-series-version": "1.0", "files": [{"name", "time"}]}) lists snapshots with their
// physical times so ParaView plays them as a time series.
// Format reference: "VTK File Formats", legacy section (vtk.org / VTK User's Guide).
// Tested in tests/unit/io/vtk_test.cpp (writes, re-reads, checks structure and values).
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>
#include <fluidbed/fluid/grid.hpp>
#include <fluidbed/io/csv.hpp>   // format_number
#include <fluidbed/io/json.hpp>  // series file
#include <fluidbed/particles/particle_store.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fluidbed::io {

class VtkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class VtkEncoding { Ascii, Binary };

// A view of one field: `tuples` entries of `components` (1 or 3) values, component fastest
// (an ArrayX, or a Matrix3X whose column n is entity n). Real data are written as double,
// integer data (ids) as 32-bit int. The caller keeps the data alive while writing.
struct VtkField {
  std::string name;
  int components = 1;
  Index tuples = 0;
  const real* data = nullptr;
  const Index* integer_data = nullptr;
};

inline VtkField scalar_field(const std::string& name, const ArrayX& values) {
  return VtkField{name, 1, values.size(), values.data(), nullptr};
}
inline VtkField vector_field(const std::string& name, const Matrix3X& values) {
  return VtkField{name, 3, values.cols(), values.data(), nullptr};
}
inline VtkField integer_field(const std::string& name, const std::vector<Index>& values) {
  return VtkField{name, 1, static_cast<Index>(values.size()), nullptr, values.data()};
}

namespace detail {

inline bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

template <class T>
void write_big_endian(std::ostream& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (host_is_little_endian())
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  out.write(reinterpret_cast<const char*>(bytes), sizeof(T));
}

class LegacyVtkWriter {
 public:
  LegacyVtkWriter(const std::string& path, const std::string& title, VtkEncoding encoding)
      : path_(path), encoding_(encoding), out_(path, std::ios::binary) {
    if (!out_) throw VtkError("cannot open '" + path + "' for writing");
    if (title.size() > 255 || title.find('\n') != std::string::npos)
      throw VtkError("VTK title must be one line of at most 255 characters");
    out_ << "# vtk DataFile Version 3.0\n" << (title.empty() ? "fluidbed" : title) << '\n'
         << (encoding == VtkEncoding::Ascii ? "ASCII" : "BINARY") << '\n';
  }
  std::ostream& text() { return out_; }

  // `count` values; ASCII puts `per_line` on each line.
  void reals(const real* values, Index count, int per_line) {
    for (Index i = 0; i < count; ++i) {
      if (encoding_ == VtkEncoding::Ascii)
        out_ << format_number(values[i]) << ((i + 1) % per_line == 0 || i + 1 == count ? '\n' : ' ');
      else
        write_big_endian<double>(out_, values[i]);
    }
    end_block();
  }
  void ints(const std::int32_t* values, Index count, int per_line) {
    for (Index i = 0; i < count; ++i) {
      if (encoding_ == VtkEncoding::Ascii)
        out_ << values[i] << ((i + 1) % per_line == 0 || i + 1 == count ? '\n' : ' ');
      else
        write_big_endian<std::int32_t>(out_, values[i]);
    }
    end_block();
  }
  void fields(const std::vector<VtkField>& list, Index expected) {
    for (const auto& f : list) {
      check_field(f, expected);
      if (f.components == 1) {
        out_ << "SCALARS " << f.name << (f.integer_data ? " int" : " double") << " 1\nLOOKUP_TABLE default\n";
      } else {
        out_ << "VECTORS " << f.name << (f.integer_data ? " int" : " double") << '\n';
      }
      const Index n = f.tuples * f.components;
      if (f.integer_data) {
        std::vector<std::int32_t> narrow(static_cast<std::size_t>(n));
        for (Index i = 0; i < n; ++i) {
          const Index v = f.integer_data[i];
          if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
            throw VtkError("VTK field '" + f.name + "': value " + std::to_string(v) + " does not fit a 32-bit int");
          narrow[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(v);
        }
        ints(narrow.data(), n, f.components == 1 ? 9 : 3);
      } else {
        reals(f.data, n, f.components == 1 ? 6 : 3);
      }
    }
  }
  void close() {
    out_.close();
    if (!out_) throw VtkError("write to '" + path_ + "' failed");
  }

 private:
  void end_block() {
    if (encoding_ == VtkEncoding::Binary) out_ << '\n';
    if (!out_) throw VtkError("write to '" + path_ + "' failed");
  }
  void check_field(const VtkField& f, Index expected) const {
    if (f.name.empty() || f.name.find_first_of(" \t\r\n") != std::string::npos)
      throw VtkError("VTK field name '" + f.name + "' must be non-empty without spaces");
    if (f.components != 1 && f.components != 3)
      throw VtkError("VTK field '" + f.name + "': components must be 1 or 3, got " + std::to_string(f.components));
    if (f.tuples != expected)
      throw VtkError("VTK field '" + f.name + "' has " + std::to_string(f.tuples) + " entries, expected " +
                     std::to_string(expected));
    if ((f.data == nullptr) == (f.integer_data == nullptr) && expected > 0)
      throw VtkError("VTK field '" + f.name + "' needs exactly one of real or integer data");
  }
  std::string path_;
  VtkEncoding encoding_;
  std::ofstream out_;
};

}  // namespace detail

// Points (e.g. particle centres, column n of `positions`) with point fields.
inline void write_vtk_points(const std::string& path, const Matrix3X& positions, const std::vector<VtkField>& fields,
                             VtkEncoding encoding = VtkEncoding::Binary, const std::string& title = "fluidbed points") {
  const Index n = positions.cols();
  if (n > std::numeric_limits<std::int32_t>::max() / 2) throw VtkError("too many points for a legacy VTK file");
  detail::LegacyVtkWriter w(path, title, encoding);
  w.text() << "DATASET POLYDATA\nPOINTS " << n << " double\n";
  w.reals(positions.data(), 3 * n, 3);
  // One vertex cell per point so that ParaView renders them (e.g. with the Point Gaussian representation).
  w.text() << "VERTICES " << n << ' ' << 2 * n << '\n';
  std::vector<std::int32_t> cells(static_cast<std::size_t>(2 * n));
  for (Index i = 0; i < n; ++i) {
    cells[static_cast<std::size_t>(2 * i)] = 1;
    cells[static_cast<std::size_t>(2 * i + 1)] = static_cast<std::int32_t>(i);
  }
  w.ints(cells.data(), 2 * n, 2);
  if (!fields.empty()) {
    w.text() << "POINT_DATA " << n << '\n';
    w.fields(fields, n);
  }
  w.close();
}

// Particles with radius [m], velocity [m/s], angular_velocity [rad/s] and id, plus `extra`
// point fields (e.g. contact count) in the store's current order.
inline void write_vtk_particles(const std::string& path, const particles::ParticleStore& store,
                                VtkEncoding encoding = VtkEncoding::Binary, const std::vector<VtkField>& extra = {},
                                const std::string& title = "fluidbed particles") {
  std::vector<VtkField> fields = {scalar_field("radius", store.radius), vector_field("velocity", store.velocity),
                                  vector_field("angular_velocity", store.angular_velocity),
                                  integer_field("id", store.id)};
  fields.insert(fields.end(), extra.begin(), extra.end());
  write_vtk_points(path, store.position, fields, encoding, title);
}

// The gas grid as a uniform image with cell fields (grid.linear order: x fastest).
inline void write_vtk_grid(const std::string& path, const fluid::Grid& grid, const std::vector<VtkField>& cell_fields,
                           VtkEncoding encoding = VtkEncoding::Binary, const std::string& title = "fluidbed gas") {
  grid.validate();
  detail::LegacyVtkWriter w(path, title, encoding);
  w.text() << "DATASET STRUCTURED_POINTS\nDIMENSIONS " << grid.cells[0] + 1 << ' ' << grid.cells[1] + 1 << ' '
           << grid.cells[2] + 1 << "\nORIGIN " << format_number(grid.origin.x()) << ' '
           << format_number(grid.origin.y()) << ' ' << format_number(grid.origin.z()) << "\nSPACING "
           << format_number(grid.spacing.x()) << ' ' << format_number(grid.spacing.y()) << ' '
           << format_number(grid.spacing.z()) << '\n';
  if (!cell_fields.empty()) {
    w.text() << "CELL_DATA " << grid.cell_count() << '\n';
    w.fields(cell_fields, grid.cell_count());
  }
  w.close();
}

// `files`: (file name relative to the series file, physical time [s]) in playing order.
inline void write_vtk_series(const std::string& path, const std::vector<std::pair<std::string, double>>& files) {
  Json list = Json::array();
  for (const auto& f : files) list.push_back(Json::object({{"name", f.first}, {"time", f.second}}));
  write_json(path, Json::object({{"file-series-version", "1.0"}, {"files", list}}));
}

}  // namespace fluidbed::io
