// Plain-text particle states shared with other engines (bench/peers): one particle per line
// `x y z radius` in metres, '#' comment lines, and a header line
// `# box xlo xhi ylo yhi zlo zhi` giving the domain. Tested in tests/unit/io/particle_state_file_test.cpp.
#pragma once

#include <fluidbed/core/error.hpp>
#include <fluidbed/core/types.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fluidbed::io {

struct ParticleStateFile {
  Vec3 lower = Vec3::Zero(), upper = Vec3::Zero();
  Matrix3X position;
  ArrayX radius;
};

inline void write_particle_state(const std::string& path, const ParticleStateFile& s) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write particle state '" + path + "'");
  out.precision(17);
  out << "# fluidbed particle state: x y z radius [m]\n";
  out << "# box " << s.lower[0] << " " << s.upper[0] << " " << s.lower[1] << " " << s.upper[1] << " " << s.lower[2] << " "
      << s.upper[2] << "\n";
  for (Index i = 0; i < s.radius.size(); ++i)
    out << s.position(0, i) << " " << s.position(1, i) << " " << s.position(2, i) << " " << s.radius(i) << "\n";
  if (!out) throw std::runtime_error("writing particle state '" + path + "' failed");
}

inline ParticleStateFile read_particle_state(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read particle state '" + path + "'");
  ParticleStateFile s;
  bool has_box = false;
  std::vector<real> values;
  std::string line;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::istringstream h(line.substr(1));
      std::string word;
      h >> word;
      if (word == "box") {
        if (!(h >> s.lower[0] >> s.upper[0] >> s.lower[1] >> s.upper[1] >> s.lower[2] >> s.upper[2]))
          throw std::runtime_error(path + ":" + std::to_string(line_number) + ": malformed '# box' header");
        has_box = true;
      }
      continue;
    }
    std::istringstream row(line);
    real v[4];
    std::string rest;
    if (!(row >> v[0] >> v[1] >> v[2] >> v[3]) || (row >> rest))
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": expected 'x y z radius'");
    if (!(v[3] > 0.0)) throw std::runtime_error(path + ":" + std::to_string(line_number) + ": radius must be > 0");
    values.insert(values.end(), v, v + 4);
  }
  if (!has_box) throw std::runtime_error(path + ": missing '# box xlo xhi ylo yhi zlo zhi' header");
  const Index n = static_cast<Index>(values.size() / 4);
  s.position.resize(3, n);
  s.radius.resize(n);
  for (Index i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) s.position(a, i) = values[static_cast<std::size_t>(4 * i + a)];
    s.radius(i) = values[static_cast<std::size_t>(4 * i + 3)];
  }
  return s;
}

}  // namespace fluidbed::io
