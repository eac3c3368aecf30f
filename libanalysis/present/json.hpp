#pragma once
// The one JSON writer of granflow: `granflow analyze --json`, every study's
// --json and `granflow accuracy --json` go through JsonWriter, so escaping,
// numbers and layout are decided once. Numbers are the shortest text that
// reads back to the same double (std::to_chars), NaN and infinities (which
// JSON lacks) null, so equal results give equal files.
//
// Two ways to use it: stream with JsonWriter (the analyze report, written as
// it is read), or build a Json value and dump() it (the studies, whose parts
// are assembled in several functions).
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace granflow::present {

class JsonWriter {
 public:
  explicit JsonWriter(int indent = 2) : indent_(indent) {}
  JsonWriter& begin_object();
  JsonWriter& end_object();
  // flat: the elements on one line, "[1, 2, 3]" (series stay readable);
  // otherwise one element a line.
  JsonWriter& begin_array(bool flat = false);
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(double v);
  JsonWriter& value(std::int64_t v);
  JsonWriter& value(std::size_t v) { return value(static_cast<std::int64_t>(v)); }
  JsonWriter& value(int v) { return value(static_cast<std::int64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const std::string& v) { return value(std::string_view(v)); }
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& null();
  template <class T>
  JsonWriter& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }
  // key: [v0, v1, ...] on one line.
  template <class T>
  JsonWriter& list(std::string_view k, const std::vector<T>& values) {
    key(k).begin_array(true);
    for (const auto& v : values) value(v);
    return end_array();
  }
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  struct Open {
    bool empty = true;  // nothing written in it yet
    bool flat = false;
  };
  void before_value();
  JsonWriter& close(char bracket);
  void newline();
  std::string out_;
  std::vector<Open> open_;
  bool after_key_ = false;
  int indent_;
};

// An ordered JSON value, written by JsonWriter. Arrays of plain values are
// written flat, arrays holding objects or arrays one element a line.
class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() : v_(nullptr) {}
  Json(std::nullptr_t) : v_(nullptr) {}
  Json(bool b) : v_(b) {}
  Json(double x) : v_(x) {}
  Json(int x) : v_(static_cast<std::int64_t>(x)) {}
  Json(std::int64_t x) : v_(x) {}
  Json(std::size_t x) : v_(static_cast<std::int64_t>(x)) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  Json(Array a) : v_(std::move(a)) {}
  Json(const std::vector<double>& xs);
  Json(const std::vector<std::string>& xs);

  static Json object() { Json j; j.v_ = Object{}; return j; }
  // An object from its members in order: {{"a", 1}, {"b", x}}.
  static Json object(std::initializer_list<std::pair<const char*, Json>> members);
  static Json array() { Json j; j.v_ = Array{}; return j; }

  // Object: add (or replace) a member; returns it.
  Json& operator[](const std::string& key);
  // Object: add (or replace) members in order; returns this object.
  Json& add(std::initializer_list<std::pair<const char*, Json>> members);
  // Array: append.
  void push(Json value);

  // The text, ending in a newline.
  std::string dump(int indent = 2) const;
  void write(JsonWriter& w) const;

 private:
  std::variant<std::nullptr_t, bool, double, std::int64_t, std::string, Array, Object> v_;
};

}  // namespace granflow::present
