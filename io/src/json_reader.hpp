#pragma once
// Reading the project's JSON documents (FLEET.json, light maps) with errors that name the source
// and the JSON path of the field. Error: constructed from (source, path, reason).

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace v2vlp::io {

// "a.b", or "b" at the document's top level (path "").
inline std::string json_join(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }
inline std::string json_index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

template <class Error>
class JsonReader {
 public:
  using json = nlohmann::json;
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const { throw Error(source_, path, reason); }

  // The whole document, which must be an object; malformed JSON is an Error too.
  json parse_object(std::istream& in, const std::string& what) const {
    json doc;
    try {
      doc = json::parse(in);
    } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond double (1e400)
      fail("", std::string("malformed JSON: ") + e.what());
    }
    if (!doc.is_object()) fail("", "the document must be an object with " + what);
    return doc;
  }

  const json& member(const json& object, const std::string& path, const char* key) const {
    auto it = object.find(key);
    if (it == object.end()) fail(json_join(path, key), "missing");
    return *it;
  }

  double number(const json& object, const std::string& path, const char* key) const {
    return as_number(member(object, path, key), json_join(path, key));
  }
  double number_or(const json& object, const std::string& path, const char* key, double fallback) const {
    auto it = object.find(key);
    return it == object.end() ? fallback : as_number(*it, json_join(path, key));
  }
  double as_number(const json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, "must be a number, not " + std::string(value.type_name()));
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    return v;
  }
  double positive(const json& object, const std::string& path, const char* key) const {
    const double v = number(object, path, key);
    if (!(v > 0.0)) fail(json_join(path, key), "must be > 0");
    return v;
  }
  std::uint32_t id(const json& object, const std::string& path, const char* key) const {
    const json& v = member(object, path, key);
    if (!v.is_number_integer() || v.get<long long>() < 0 ||
        v.get<long long>() > static_cast<long long>(std::numeric_limits<std::uint32_t>::max()))
      fail(json_join(path, key), "must be an integer in [0, 4294967295]");
    return static_cast<std::uint32_t>(v.get<long long>());
  }
  const json& array(const json& object, const std::string& path, const char* key) const {
    const json& v = member(object, path, key);
    if (!v.is_array()) fail(json_join(path, key), "must be an array");
    return v;
  }

 private:
  std::string source_;
};

}  // namespace v2vlp::io
