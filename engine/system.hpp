// Systems: per-entity functions that declare which components they read and write.
//
// make_system derives the declaration from the function's signature, as EnTT's organizer does:
//   const T&  -> reads T (the system runs only on entities that have T)
//   const T*  -> reads T if the entity has it (nullptr when not): an optional input
//   T&        -> writes T (default-constructed before the call if absent)
//   EntityId  -> the entity's stable id (a seed for per-entity randomness, for instance)
// A system may touch no other component: debug builds (FREEHOI_CHECK_ACCESS) check every
// access against the declaration and abort on an undeclared one, naming the system and the
// component (engine/declared_access.hpp).
//
//   auto sample = make_system("sample_points",
//       [](EntityId id, const ObjectMesh& mesh, ObjectPoints& out) { ... });
//
// A system reports a bad sample by throwing (ComponentError names the component and can carry
// a category and structured detail); the scheduler turns that into a Failure component on the
// entity (engine/failure.hpp) and the run goes on.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "engine/component_access.hpp"
#include "engine/entity.hpp"
#include "engine/settings.hpp"

namespace freehoi {

// What a system throws when one component of one entity is unusable. `detail` (a JSON object)
// and `category` go into the Failure's fields of the same names.
class ComponentError : public std::runtime_error {
 public:
  ComponentError(std::string component, const std::string& message,
                 nlohmann::json detail = nlohmann::json::object(), std::string category = "")
      : std::runtime_error(component + ": " + message),
        component_(std::move(component)),
        message_(message),
        detail_(std::move(detail)),
        category_(std::move(category)) {}
  const std::string& component() const { return component_; }
  const std::string& message() const { return message_; }
  const nlohmann::json& detail() const { return detail_; }
  const std::string& category() const { return category_; }

 private:
  std::string component_, message_;
  nlohmann::json detail_;
  std::string category_;
};

struct System {
  std::string name;
  std::string version = "1";
  // The system's parameters as a JSON value, recorded in Provenance as canonical text.
  nlohmann::json settings = nlohmann::json::object();
  // reads: needed (an entity without one is skipped); optional_reads: read when present.
  std::vector<const ComponentInfo*> reads, optional_reads, writes;
  std::function<void(ComponentAccess&)> run;  // one entity; may throw
};

namespace detail {

template <class F>
struct call_signature : call_signature<decltype(&F::operator())> {};
template <class C, class R, class... A>
struct call_signature<R (C::*)(A...) const> {
  using args = std::tuple<A...>;
};
template <class C, class R, class... A>
struct call_signature<R (C::*)(A...)> {
  using args = std::tuple<A...>;
};
template <class R, class... A>
struct call_signature<R (*)(A...)> {
  using args = std::tuple<A...>;
};

template <class A>
void declare(System& s) {
  using T = std::remove_cvref_t<A>;
  if constexpr (std::is_same_v<T, EntityId>) {
  } else if constexpr (std::is_pointer_v<T>) {
    using C = std::remove_pointer_t<T>;
    static_assert(std::is_const_v<C>, "an optional read is const T*");
    s.optional_reads.push_back(&component_info<std::remove_const_t<C>>());
  } else if constexpr (std::is_const_v<std::remove_reference_t<A>>) {
    static_assert(std::is_lvalue_reference_v<A>, "read components as const T&");
    s.reads.push_back(&component_info<T>());
  } else {
    static_assert(std::is_lvalue_reference_v<A>, "write components as T&");
    s.writes.push_back(&component_info<T>());
  }
}

template <class A>
decltype(auto) fetch(ComponentAccess& e) {
  using T = std::remove_cvref_t<A>;
  if constexpr (std::is_same_v<T, EntityId>) {
    return e.id();
  } else if constexpr (std::is_pointer_v<T>) {
    return static_cast<T>(e.find<std::remove_const_t<std::remove_pointer_t<T>>>());
  } else if constexpr (std::is_const_v<std::remove_reference_t<A>>) {
    return static_cast<const T&>(*e.find<T>());
  } else {
    static const ComponentInfo& info = component_info<T>();
    return static_cast<T&>(*static_cast<T*>(e.emplace(info)));
  }
}

template <class F, class... A>
void invoke(F& f, ComponentAccess& e, std::tuple<A...>*) {
  f(fetch<A>(e)...);
}

}  // namespace detail

template <class F>
System make_system(std::string name, F fn) {
  using Args = typename detail::call_signature<std::decay_t<F>>::args;
  System s;
  s.name = std::move(name);
  [&]<class... A>(std::tuple<A...>*) { (detail::declare<A>(s), ...); }(static_cast<Args*>(nullptr));
  s.run = [fn = std::move(fn)](ComponentAccess& e) mutable {
    detail::invoke(fn, e, static_cast<Args*>(nullptr));
  };
  return s;
}

}  // namespace freehoi
