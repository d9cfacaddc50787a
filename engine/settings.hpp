// Settings structs: a command's or a stage's parameters, each field listed once, in a visit
// like a component's (engine/field.hpp):
//
//   struct ElevationSearchSettings {
//     double coarse = 10;
//     double min_iou = 0.6;
//     template <class Self, class V>
//     static void visit(Self& s, V& v) {
//       v("coarse", s.coarse, "deg: step of the coarse elevation grid");
//       v("min_iou", s.min_iou, "below: Geometric Reconstruction Failure");
//     }
//   };
//
// That one visit gives the JSON a settings file holds (`freehoi COMMAND --settings F.json`),
// `freehoi settings COMMAND` prints, a system records in Provenance and `freehoi rerun` reads
// back; the default is the member's initialiser, written nowhere else. The third argument says
// the field's unit and meaning (`freehoi settings COMMAND --describe`).
//
// Field types: bool, integers, floating point, std::string, enums (with an ADL function
// `const std::vector<std::string>& setting_names(E)` naming the values in order), std::vector
// and std::array of those, and nested settings structs (objects in the JSON).
//
// Reading is strict: a key the struct does not have, or a value of the wrong type or out of
// the field's range, is a SettingsError naming the key's path ("reconstruct.elevation.coarse")
// and what is wrong. Keys the JSON leaves out keep their current values, so a file need hold
// only what it changes.
#pragma once

#include <array>
#include <charconv>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace freehoi {

class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One field of a settings struct, for --describe: its path, its current value, what it is.
struct SettingDescription {
  std::string path;
  nlohmann::json value;
  std::string about;
};

namespace settings_detail {

struct Probe {
  template <class F>
  void operator()(const char*, F&, const char*) {}
};

template <class T, class = void>
struct has_visit : std::false_type {};
template <class T>
struct has_visit<T, std::void_t<decltype(T::template visit<T, Probe>)>> : std::true_type {};

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};

template <class F>
nlohmann::json to_json(const F& f);

struct Writer {
  nlohmann::json* out;
  template <class F>
  void operator()(const char* key, const F& f, const char*) {
    (*out)[key] = to_json(f);
  }
};

template <class F>
nlohmann::json to_json(const F& f) {
  if constexpr (has_visit<F>::value) {
    nlohmann::json j = nlohmann::json::object();
    Writer w{&j};
    F::visit(f, w);
    return j;
  } else if constexpr (std::is_enum_v<F>) {
    const auto& names = setting_names(F{});
    const auto i = static_cast<std::size_t>(f);
    return i < names.size() ? nlohmann::json(names[i]) : nlohmann::json(static_cast<int>(i));
  } else if constexpr (is_vector<F>::value || is_array<F>::value) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& x : f) j.push_back(to_json(x));
    return j;
  } else if constexpr (std::is_same_v<F, float>) {
    // The shortest decimal that reads back as the same float (0.1f is 0.1, not the double
    // 0.100000001490116...).
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, f).ptr;
    return std::strtod(std::string(buf, end).c_str(), nullptr);
  } else if constexpr (std::is_same_v<F, bool> || std::is_arithmetic_v<F> ||
                       std::is_same_v<F, std::string>) {
    return f;
  } else {
    static_assert(sizeof(F) == 0, "a settings field of a type settings.hpp does not know");
  }
}

[[noreturn]] inline void bad(const std::string& path, const std::string& what,
                             const nlohmann::json& got) {
  throw SettingsError("setting " + path + ": " + what + ", got " + got.dump());
}

template <class F>
void from_json(F& f, const nlohmann::json& j, const std::string& path);

struct Reader {
  const nlohmann::json* in;
  std::string path;
  std::set<std::string> known;
  template <class F>
  void operator()(const char* key, F& f, const char*) {
    known.insert(key);
    if (const auto it = in->find(key); it != in->end())
      from_json(f, *it, path.empty() ? key : path + "." + key);
  }
};

template <class F>
void from_json(F& f, const nlohmann::json& j, const std::string& path) {
  if constexpr (has_visit<F>::value) {
    if (!j.is_object()) bad(path, "needs an object", j);
    Reader r{&j, path, {}};
    F::visit(f, r);
    for (const auto& [key, value] : j.items())
      if (!r.known.count(key)) {
        std::string known;
        for (const auto& k : r.known) known += (known.empty() ? "" : ", ") + k;
        throw SettingsError("unknown setting " + (path.empty() ? key : path + "." + key) +
                            " (known here: " + known + ")");
      }
  } else if constexpr (std::is_enum_v<F>) {
    const auto& names = setting_names(F{});
    if (j.is_string())
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == j.get<std::string>()) {
          f = static_cast<F>(i);
          return;
        }
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    bad(path, "needs one of " + all, j);
  } else if constexpr (is_vector<F>::value) {
    if (!j.is_array()) bad(path, "needs an array", j);
    F out(j.size());
    for (std::size_t i = 0; i < j.size(); ++i)
      from_json(out[i], j[i], path + "[" + std::to_string(i) + "]");
    f = std::move(out);
  } else if constexpr (is_array<F>::value) {
    if (!j.is_array() || j.size() != f.size())
      bad(path, "needs an array of " + std::to_string(f.size()), j);
    for (std::size_t i = 0; i < f.size(); ++i)
      from_json(f[i], j[i], path + "[" + std::to_string(i) + "]");
  } else if constexpr (std::is_same_v<F, bool>) {
    if (!j.is_boolean()) bad(path, "needs true or false", j);
    f = j.get<bool>();
  } else if constexpr (std::is_integral_v<F>) {
    if (!j.is_number_integer()) bad(path, "needs an integer", j);
    if (j.is_number_unsigned()) {
      const auto v = j.get<std::uint64_t>();
      if (v > static_cast<std::uint64_t>(std::numeric_limits<F>::max()))
        bad(path, "is out of range", j);
      f = static_cast<F>(v);
    } else {
      const auto v = j.get<std::int64_t>();
      if (v < static_cast<std::int64_t>(std::numeric_limits<F>::min()) ||
          (v > 0 && static_cast<std::uint64_t>(v) >
                        static_cast<std::uint64_t>(std::numeric_limits<F>::max())))
        bad(path, std::is_unsigned_v<F> ? "needs a number >= 0" : "is out of range", j);
      f = static_cast<F>(v);
    }
  } else if constexpr (std::is_floating_point_v<F>) {
    if (!j.is_number()) bad(path, "needs a number", j);
    f = j.get<F>();
  } else if constexpr (std::is_same_v<F, std::string>) {
    if (!j.is_string()) bad(path, "needs a string", j);
    f = j.get<std::string>();
  } else {
    static_assert(sizeof(F) == 0, "a settings field of a type settings.hpp does not know");
  }
}

struct Describer {
  std::vector<SettingDescription>* out;
  std::string path;
  template <class F>
  void operator()(const char* key, const F& f, const char* about) {
    const std::string p = path.empty() ? key : path + "." + key;
    if constexpr (has_visit<F>::value) {
      Describer d{out, p};
      F::visit(f, d);
    } else {
      out->push_back({p, to_json(f), about});
    }
  }
};

}  // namespace settings_detail

// The settings as JSON, every field.
template <class T>
nlohmann::json settings_to_json(const T& settings) {
  return settings_detail::to_json(settings);
}

// Sets the fields `json` names (others keep their values); throws SettingsError naming the
// path of a key that is unknown or a value of the wrong type. `path` prefixes the keys' paths
// in errors ("" for a whole file).
template <class T>
void settings_from_json(T& settings, const nlohmann::json& json, const std::string& path = "") {
  settings_detail::from_json(settings, json, path);
}

// Every leaf field: its dotted path, its value, its description.
template <class T>
std::vector<SettingDescription> describe_settings(const T& settings) {
  std::vector<SettingDescription> out;
  settings_detail::Describer d{&out, ""};
  T::visit(settings, d);
  return out;
}

}  // namespace freehoi
