#include "libanalysis/present/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace granflow::present {

void JsonWriter::newline() {
  if (indent_ <= 0) return;
  out_ += '\n';
  out_.append(open_.size() * static_cast<std::size_t>(indent_), ' ');
}

void JsonWriter::before_value() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (open_.empty()) return;
  Open& o = open_.back();
  if (o.flat) {
    if (!o.empty) out_ += ", ";
  } else {
    if (!o.empty) out_ += ',';
    newline();
  }
  o.empty = false;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  open_.push_back({});
  return *this;
}

JsonWriter& JsonWriter::begin_array(bool flat) {
  before_value();
  out_ += '[';
  open_.push_back({true, flat});
  return *this;
}

JsonWriter& JsonWriter::close(char bracket) {
  const Open o = open_.back();
  open_.pop_back();
  if (!o.empty && !o.flat) newline();
  out_ += bracket;
  return *this;
}

JsonWriter& JsonWriter::end_object() { return close('}'); }
JsonWriter& JsonWriter::end_array() { return close(']'); }

JsonWriter& JsonWriter::key(std::string_view k) {
  value(k);
  out_ += indent_ > 0 ? ": " : ":";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  before_value();
  if (!std::isfinite(v)) {
    out_ += "null";
    return *this;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out_.append(buf, r.ptr);
  return *this;
}

JsonWriter& JsonWriter::value(std::int64_t v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  before_value();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view v) {
  before_value();
  out_ += '"';
  for (const char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out_ += "\\\""; break;
      case '\\': out_ += "\\\\"; break;
      case '\n': out_ += "\\n"; break;
      case '\t': out_ += "\\t"; break;
      case '\r': out_ += "\\r"; break;
      default:
        if (c < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", c);
          out_ += esc;
        } else {
          out_ += ch;  // UTF-8 passes through
        }
    }
  }
  out_ += '"';
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  return *this;
}

Json::Json(const std::vector<double>& xs) : v_(Array{}) {
  auto& a = std::get<Array>(v_);
  for (double x : xs) a.emplace_back(x);
}

Json::Json(const std::vector<std::string>& xs) : v_(Array{}) {
  auto& a = std::get<Array>(v_);
  for (const auto& x : xs) a.emplace_back(x);
}

Json Json::object(std::initializer_list<std::pair<const char*, Json>> members) {
  Json j = object();
  j.add(members);
  return j;
}

Json& Json::add(std::initializer_list<std::pair<const char*, Json>> members) {
  for (const auto& [k, v] : members) (*this)[k] = v;
  return *this;
}

Json& Json::operator[](const std::string& key) {
  if (std::holds_alternative<std::nullptr_t>(v_)) v_ = Object{};
  auto& o = std::get<Object>(v_);
  for (auto& [k, v] : o)
    if (k == key) return v;
  o.emplace_back(key, Json());
  return o.back().second;
}

void Json::push(Json value) {
  if (std::holds_alternative<std::nullptr_t>(v_)) v_ = Array{};
  std::get<Array>(v_).push_back(std::move(value));
}

void Json::write(JsonWriter& w) const {
  if (std::holds_alternative<std::nullptr_t>(v_)) {
    w.null();
  } else if (auto b = std::get_if<bool>(&v_)) {
    w.value(*b);
  } else if (auto x = std::get_if<double>(&v_)) {
    w.value(*x);
  } else if (auto i = std::get_if<std::int64_t>(&v_)) {
    w.value(*i);
  } else if (auto s = std::get_if<std::string>(&v_)) {
    w.value(std::string_view(*s));
  } else if (auto a = std::get_if<Array>(&v_)) {
    bool flat = true;
    for (const auto& e : *a)
      if (std::holds_alternative<Array>(e.v_) || std::holds_alternative<Object>(e.v_)) flat = false;
    w.begin_array(flat);
    for (const auto& e : *a) e.write(w);
    w.end_array();
  } else {
    w.begin_object();
    for (const auto& [k, v] : std::get<Object>(v_)) {
      w.key(k);
      v.write(w);
    }
    w.end_object();
  }
}

std::string Json::dump(int indent) const {
  JsonWriter w(indent);
  write(w);
  return w.str() + "\n";
}

}  // namespace granflow::present
