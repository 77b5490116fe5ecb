// A small JSON value (null, bool, number, string, array, object with keys kept in insertion
// order), a writer and a strict parser (RFC 8259) -- enough for run summaries and fit
// reports. Numbers are written with the shortest text that reads back to the same double
// (so a write/parse round trip is exact); NaN and infinities, which JSON cannot hold, are
// written as null. Strings are UTF-8; '"', '\\' and control characters are escaped.
// Tested in tests/unit/io/json_test.cpp.
#pragma once

#include <fluidbed/io/csv.hpp>  // format_number

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fluidbed::io {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Member = std::pair<std::string, Json>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  Json(double x) : type_(Type::Number), number_(x) {}
  Json(int x) : Json(static_cast<double>(x)) {}
  Json(long x) : Json(static_cast<double>(x)) {}
  Json(long long x) : Json(static_cast<double>(x)) {}
  Json(unsigned x) : Json(static_cast<double>(x)) {}
  Json(unsigned long x) : Json(static_cast<double>(x)) {}
  Json(unsigned long long x) : Json(static_cast<double>(x)) {}
  Json(const char* s) : type_(Type::String), string_(s) {}
  Json(std::string s) : type_(Type::String), string_(std::move(s)) {}

  static Json array(std::vector<Json> items = {}) {
    Json j;
    j.type_ = Type::Array;
    j.items_ = std::move(items);
    return j;
  }
  static Json object(std::vector<Member> members = {}) {
    Json j;
    j.type_ = Type::Object;
    j.members_ = std::move(members);
    return j;
  }
  template <class Sequence>
  static Json numbers(const Sequence& values) {
    Json j = array();
    for (const auto& v : values) j.push_back(static_cast<double>(v));
    return j;
  }

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  bool is_number() const { return type_ == Type::Number; }
  bool is_string() const { return type_ == Type::String; }
  bool is_array() const { return type_ == Type::Array; }
  bool is_object() const { return type_ == Type::Object; }

  bool as_bool() const { return expect(Type::Bool).bool_; }
  double as_number() const { return expect(Type::Number).number_; }
  const std::string& as_string() const { return expect(Type::String).string_; }
  const std::vector<Json>& items() const { return expect(Type::Array).items_; }
  const std::vector<Member>& members() const { return expect(Type::Object).members_; }
  std::size_t size() const { return type_ == Type::Array ? items_.size() : members().size(); }

  void push_back(Json value) {
    expect(Type::Array);
    items_.push_back(std::move(value));
  }
  // Sets `key` (replacing an existing member, else appending) and returns *this for chaining.
  Json& set(const std::string& key, Json value) {
    expect(Type::Object);
    for (auto& m : members_)
      if (m.first == key) {
        m.second = std::move(value);
        return *this;
      }
    members_.emplace_back(key, std::move(value));
    return *this;
  }
  bool contains(const std::string& key) const {
    for (const auto& m : members())
      if (m.first == key) return true;
    return false;
  }
  const Json& operator[](const std::string& key) const {
    for (const auto& m : members())
      if (m.first == key) return m.second;
    throw JsonError("JSON object has no member '" + key + "'");
  }
  const Json& operator[](std::size_t i) const { return items().at(i); }

  // indent < 0: one line; otherwise pretty-printed with `indent` spaces per level.
  std::string dump(int indent = 2) const {
    std::string out;
    write(out, indent, 0);
    if (indent >= 0) out += '\n';
    return out;
  }

 private:
  const Json& expect(Type t) const {
    static const char* names[] = {"null", "bool", "number", "string", "array", "object"};
    if (type_ != t)
      throw JsonError(std::string("JSON value is a ") + names[int(type_)] + ", not a " + names[int(t)]);
    return *this;
  }
  static void newline(std::string& out, int indent, int depth) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * depth), ' ');
  }
  void write(std::string& out, int indent, int depth) const {
    switch (type_) {
      case Type::Null: out += "null"; break;
      case Type::Bool: out += bool_ ? "true" : "false"; break;
      case Type::Number: out += std::isfinite(number_) ? format_number(number_) : "null"; break;
      case Type::String: write_string(out, string_); break;
      case Type::Array:
        out += '[';
        for (std::size_t i = 0; i < items_.size(); ++i) {
          if (i) out += ',';
          newline(out, indent, depth + 1);
          items_[i].write(out, indent, depth + 1);
        }
        if (!items_.empty()) newline(out, indent, depth);
        out += ']';
        break;
      case Type::Object:
        out += '{';
        for (std::size_t i = 0; i < members_.size(); ++i) {
          if (i) out += ',';
          newline(out, indent, depth + 1);
          write_string(out, members_[i].first);
          out += indent < 0 ? ":" : ": ";
          members_[i].second.write(out, indent, depth + 1);
        }
        if (!members_.empty()) newline(out, indent, depth);
        out += '}';
        break;
    }
  }
  static void write_string(std::string& out, const std::string& s) {
    out += '"';
    for (unsigned char ch : s) {
      switch (ch) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        default:
          if (ch < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", ch);
            out += buf;
          } else {
            out += static_cast<char>(ch);
          }
      }
    }
    out += '"';
  }

  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<Member> members_;
};

namespace detail {

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}
  Json parse_document() {
    Json v = value();
    skip_space();
    if (pos_ != s_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw JsonError("JSON parse error at offset " + std::to_string(pos_) + ": " + what);
  }
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) ++pos_;
  }
  char peek() {
    skip_space();
    if (pos_ >= s_.size()) fail("unexpected end of text");
    return s_[pos_];
  }
  void literal(const char* word) {
    const std::string w(word);
    if (s_.compare(pos_, w.size(), w) != 0) fail("invalid literal");
    pos_ += w.size();
  }
  Json value() {
    if (++depth_ > 512) fail("nesting too deep");
    Json v;
    const char ch = peek();
    if (ch == '{') v = object();
    else if (ch == '[') v = array();
    else if (ch == '"') v = Json(string());
    else if (ch == 't') literal("true"), v = Json(true);
    else if (ch == 'f') literal("false"), v = Json(false);
    else if (ch == 'n') literal("null");
    else v = Json(number());
    --depth_;
    return v;
  }
  Json object() {
    Json obj = Json::object();
    ++pos_;
    if (peek() == '}') return ++pos_, obj;
    for (;;) {
      if (peek() != '"') fail("expected a member name");
      std::string key = string();
      if (peek() != ':') fail("expected ':'");
      ++pos_;
      obj.set(key, value());
      const char ch = peek();
      ++pos_;
      if (ch == '}') return obj;
      if (ch != ',') fail("expected ',' or '}'");
    }
  }
  Json array() {
    Json arr = Json::array();
    ++pos_;
    if (peek() == ']') return ++pos_, arr;
    for (;;) {
      arr.push_back(value());
      const char ch = peek();
      ++pos_;
      if (ch == ']') return arr;
      if (ch != ',') fail("expected ',' or ']'");
    }
  }
  double number() {
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t d = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      if (pos_ == d) fail("expected a digit");
    };
    if (s_[pos_] == '-') ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '0') ++pos_;
    else digits();
    if (pos_ < s_.size() && s_[pos_] == '.') ++pos_, digits();
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      digits();
    }
    return std::strtod(s_.substr(start, pos_ - start).c_str(), nullptr);
  }
  unsigned hex4() {
    if (pos_ + 4 > s_.size()) fail("short \\u escape");
    unsigned code = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = s_[pos_++];
      code <<= 4;
      if (c >= '0' && c <= '9') code |= unsigned(c - '0');
      else if (c >= 'a' && c <= 'f') code |= unsigned(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') code |= unsigned(c - 'A' + 10);
      else fail("bad hex digit in \\u escape");
    }
    return code;
  }
  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }
  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      const unsigned char ch = static_cast<unsigned char>(s_[pos_++]);
      if (ch == '"') return out;
      if (ch < 0x20) fail("control character in string");
      if (ch != '\\') {
        out += char(ch);
        continue;
      }
      if (pos_ >= s_.size()) fail("unterminated escape");
      const char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00) {
            if (s_.compare(pos_, 2, "\\u") != 0) fail("lone high surrogate");
            pos_ += 2;
            const unsigned low = hex4();
            if (low < 0xDC00 || low >= 0xE000) fail("bad low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default: fail(std::string("unknown escape \\") + e);
      }
    }
  }
  const std::string& s_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace detail

inline Json parse_json(const std::string& text) { return detail::JsonParser(text).parse_document(); }

inline Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw JsonError("cannot open '" + path + "' for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  try {
    return parse_json(buffer.str());
  } catch (const JsonError& e) {
    throw JsonError("'" + path + "': " + e.what());
  }
}

inline void write_json(const std::string& path, const Json& value, int indent = 2) {
  std::ofstream out(path);
  if (!out) throw JsonError("cannot open '" + path + "' for writing");
  out << value.dump(indent);
  if (!out) throw JsonError("write to '" + path + "' failed");
}

}  // namespace fluidbed::io
