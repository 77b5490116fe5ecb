// CSV writing and reading (io/csv.hpp): exact round trips, quoting, comments, and clear errors.
#include <fluidbed/io/csv.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

using namespace fluidbed::io;

namespace {
std::string scratch(const std::string& name) { return std::string(FLUIDBED_BINARY_DIR) + "/io_test_" + name; }
}  // namespace

TEST_CASE("numbers survive a CSV round trip bit for bit", "[io][csv]") {
  const double values[] = {0.1, 1.0 / 3.0, -2.5e-308, 6.02214076e23, 3.25e-7, 1e300, 0.0, -0.0, 123456789.0,
                           std::nextafter(1.0, 2.0)};
  for (double v : values) CHECK(std::strtod(format_number(v).c_str(), nullptr) == v);
  CHECK(format_number(0.1) == "0.1");  // shortest form, not 0.10000000000000001
  CHECK(format_number(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_number(-std::numeric_limits<double>::infinity()) == "-inf");

  const std::string path = scratch("roundtrip.csv");
  Eigen::MatrixXd m(3, 4);
  m << 0.1, 1.0 / 3.0, -7.0, 1e-300, 2.0, 3.0, 4.0, 5.0, std::acos(-1.0), 6.5e22, -0.0, 9.0;
  write_csv(path, {"time_s", "height_m", "pressure_Pa", "particle_velocity_m_s"}, m);
  const CsvNumeric back = read_csv_numeric(path);
  REQUIRE(back.columns.size() == 4);
  CHECK(back.columns[2] == "pressure_Pa");
  REQUIRE(back.values.rows() == 3);
  CHECK((back.values - m).norm() == 0.0);
  CHECK(back.column("height_m")(2) == 6.5e22);
  CHECK_THROWS_AS(back.column("nope"), CsvError);
}

TEST_CASE("text cells are quoted when needed and read back exactly", "[io][csv]") {
  const std::string path = scratch("text.csv");
  {
    CsvWriter w(path, {"name", "note", "value"});
    w.text_row({"glass beads", "says \"hi\", twice", "1.5"});
    w.text_row({" padded ", "line\nbreak", "2"});
    w.flush();
    CHECK(w.rows_written() == 3);
    CHECK_THROWS_AS(w.row({1.0, 2.0}), CsvError);  // wrong width
  }
  const CsvText t = read_csv_text(path);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0][0] == "glass beads");
  CHECK(t.rows[0][1] == "says \"hi\", twice");
  CHECK(t.rows[1][0] == " padded ");
  CHECK(t.rows[1][1] == "line\nbreak");
  CHECK(t.number(1, 2) == 2.0);
  CHECK(t.line[1] == 3);  // the second data row starts on file line 3
}

TEST_CASE("comments, blank lines, CRLF and spaces are accepted", "[io][csv]") {
  std::istringstream in("# source: the paper\r\n\r\na, b ,c\r\n1, 2.5 ,3\r\n# mid comment\n\n4,5,6e-3\n");
  const CsvNumeric t = read_csv_numeric(in, "inline");
  REQUIRE(t.columns == std::vector<std::string>{"a", "b", "c"});
  REQUIRE(t.values.rows() == 2);
  CHECK(t.values(0, 1) == 2.5);
  CHECK(t.values(1, 2) == 6e-3);
}

TEST_CASE("malformed CSV gives messages with file, line and column", "[io][csv]") {
  auto message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_csv_numeric(in, "bad.csv");
    } catch (const CsvError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message("a,b\n1,2\n3\n"), Catch::Contains("bad.csv' line 3: 1 fields, the header has 2"));
  CHECK_THAT(message("a,b\n1,x2\n"), Catch::Contains("line 2, column 'b': 'x2' is not a number"));
  CHECK_THAT(message("a,b\n1,\n"), Catch::Contains("column 'b': '' is not a number"));
  CHECK_THAT(message("a,b\n1,2.5.1\n"), Catch::Contains("'2.5.1' is not a number"));
  CHECK_THAT(message("a,b\n1,\"2\n"), Catch::Contains("unterminated quoted field"));
  CHECK_THAT(message("a,b\n\"1\"x,2\n"), Catch::Contains("text after a closing quote"));
  CHECK_THAT(message("# only a comment\n"), Catch::Contains("no header row"));
  CHECK_THAT(message("a,,c\n"), Catch::Contains("empty column name"));
  CHECK_THROWS_AS(read_csv_numeric(scratch("does_not_exist.csv")), CsvError);
  CHECK_THROWS_AS(CsvWriter("/nonexistent_dir/x.csv", {"a"}), CsvError);
}
