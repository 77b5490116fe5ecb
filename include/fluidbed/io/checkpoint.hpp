// Binary checkpoints: a sequence of named, typed, sized records, read back in the same order
// with every name, type and size checked, so a restart either restores the exact bits or
// stops with a message saying which record did not match. Tested in tests/unit/io/checkpoint_test.cpp.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fluidbed::io {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CheckpointWriter {
 public:
  explicit CheckpointWriter(const std::string& path) : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
    if (!out_) throw CheckpointError("cannot open checkpoint '" + path + "' for writing");
    out_.write(magic, sizeof(magic));
  }
  template <class T>
  void write(const std::string& name, const T* data, std::size_t count) {
    static_assert(std::is_trivially_copyable<T>::value, "checkpoint records hold plain data");
    header(name, sizeof(T), count);
    out_.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(sizeof(T) * count));
    if (!out_) throw CheckpointError("write failed for record '" + name + "' of '" + path_ + "'");
  }
  template <class T>
  void write(const std::string& name, const std::vector<T>& v) { write(name, v.data(), v.size()); }
  template <class T>
  void write_value(const std::string& name, const T& value) { write(name, &value, 1); }
  void close() {
    out_.close();
    if (!out_) throw CheckpointError("closing checkpoint '" + path_ + "' failed");
  }

 private:
  void header(const std::string& name, std::size_t element, std::size_t count) {
    const std::uint64_t h[3] = {name.size(), element, count};
    out_.write(reinterpret_cast<const char*>(h), sizeof(h));
    out_.write(name.data(), static_cast<std::streamsize>(name.size()));
  }
  std::string path_;
  std::ofstream out_;

 public:
  static constexpr char magic[8] = {'F', 'B', 'C', 'K', 'P', 'T', '0', '1'};
};

class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw CheckpointError("cannot open checkpoint '" + path + "' for reading");
    char m[8];
    in_.read(m, sizeof(m));
    if (!in_ || std::memcmp(m, CheckpointWriter::magic, sizeof(m)) != 0)
      throw CheckpointError("'" + path + "' is not a fluidbed checkpoint");
  }
  // Reads a record of unknown length (resizes v).
  template <class T>
  void read(const std::string& name, std::vector<T>& v) {
    const std::uint64_t count = header(name, sizeof(T));
    v.resize(count);
    payload(name, v.data(), count);
  }
  // Reads a record whose length must equal `count`.
  template <class T>
  void read(const std::string& name, T* data, std::size_t count) {
    const std::uint64_t stored = header(name, sizeof(T));
    if (stored != count)
      throw CheckpointError("record '" + name + "' of '" + path_ + "' holds " + std::to_string(stored) +
                            " values, expected " + std::to_string(count));
    payload(name, data, count);
  }
  template <class T>
  T read_value(const std::string& name) {
    T value{};
    read(name, &value, 1);
    return value;
  }

 private:
  std::uint64_t header(const std::string& name, std::size_t element) {
    std::uint64_t h[3];
    in_.read(reinterpret_cast<char*>(h), sizeof(h));
    if (!in_) throw CheckpointError("'" + path_ + "' ends before record '" + name + "'");
    if (h[0] > 4096) throw CheckpointError("'" + path_ + "' is corrupt before record '" + name + "'");
    std::string stored(h[0], '\0');
    in_.read(&stored[0], static_cast<std::streamsize>(h[0]));
    if (stored != name) throw CheckpointError("'" + path_ + "': expected record '" + name + "', found '" + stored + "'");
    if (h[1] != element) throw CheckpointError("record '" + name + "' of '" + path_ + "' has the wrong element size");
    return h[2];
  }
  template <class T>
  void payload(const std::string& name, T* data, std::uint64_t count) {
    in_.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(sizeof(T) * count));
    if (!in_) throw CheckpointError("'" + path_ + "' ends inside record '" + name + "'");
  }
  std::string path_;
  std::ifstream in_;
};

}  // namespace fluidbed::io
