#include "service/http/json_body.hpp"

#include <optional>
#include <vector>

#include "service/http/api_types.hpp"

namespace soilcal::service {
namespace {
using nlohmann::json;

// Builds the document like nlohmann's DOM parser, and knows the path of every value, so that
// a refusal can name its field.
class StrictDom final : public nlohmann::json_sax<json> {
 public:
  json root;
  std::optional<ApiError> error;

  bool null() override { return add(nullptr); }
  bool boolean(bool v) override { return add(v); }
  bool number_integer(number_integer_t v) override { return add(v); }
  bool number_unsigned(number_unsigned_t v) override { return add(v); }
  bool number_float(number_float_t v, const string_t&) override { return add(v); }
  bool string(string_t& v) override { return add(v); }
  bool binary(binary_t&) override { return fail("binary values are not JSON"); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    key_ = k;
    if (stack_.back().value->contains(k)) return fail("appears twice in the same object");
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    // 406: a number the lexer read but a double cannot hold (nlohmann's out_of_range.406).
    if (e.id == 406) return fail("is a number outside the range of a double");
    const std::string where = path();
    error = ApiError(
        400, "bad_json",
        std::string("the body is not valid JSON") + (where.empty() ? "" : " (at " + where + ")") + ": " + e.what(),
        where.empty() ? std::nullopt : std::optional<std::string>(where));
    return false;
  }

 private:
  struct Level {
    json* value;
    std::string path;
  };

  // The path of the value being read now: the key of an object, the next index of an array.
  std::string path() const {
    if (stack_.empty()) return "";
    const Level& top = stack_.back();
    if (top.value->is_array()) return top.path + "[" + std::to_string(top.value->size()) + "]";
    return top.path.empty() ? key_ : top.path + "." + key_;
  }
  bool fail(const std::string& problem) {
    const std::string where = path();
    error = ApiError(400, "bad_json", (where.empty() ? "the body" : where) + " " + problem,
                     where.empty() ? std::nullopt : std::optional<std::string>(where));
    return false;
  }
  template <class V>
  json* place(V&& v) {
    if (stack_.empty()) {
      root = json(std::forward<V>(v));
      return &root;
    }
    json& top = *stack_.back().value;
    if (top.is_array()) {
      top.push_back(json(std::forward<V>(v)));
      return &top.back();
    }
    json& slot = top[key_];
    slot = json(std::forward<V>(v));
    return &slot;
  }
  template <class V>
  bool add(V&& v) {
    place(std::forward<V>(v));
    return true;
  }
  bool open(json container) {
    // No document of the API nests deeper; much deeper ones only cost stack in later passes.
    if (stack_.size() >= kMaxDepth) return fail("nests deeper than " + std::to_string(kMaxDepth) + " levels");
    const std::string p = path();
    stack_.push_back({place(std::move(container)), p});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  static constexpr std::size_t kMaxDepth = 32;
  std::vector<Level> stack_;
  std::string key_;
};

}  // namespace

json parse_json_body(const std::string& body) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ApiError(400, "empty_body", "the body is empty: send a JSON object ({} for every default)");
  StrictDom dom;
  const bool ok = json::sax_parse(body, &dom, json::input_format_t::json, true);
  if (dom.error) throw *dom.error;
  if (!ok) throw ApiError(400, "bad_json", "the body is not valid JSON");
  return std::move(dom.root);
}

std::string dump_safe(const json& j, int indent) { return j.dump(indent, ' ', false, json::error_handler_t::replace); }

}  // namespace soilcal::service
