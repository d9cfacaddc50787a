// A system's view of one entity with every access checked against its declaration
// (System::reads, optional_reads, writes): find() of a type it reads or writes, emplace() and
// remove() of one it writes. An undeclared access aborts, naming the system and the component:
// the scheduler derives its graph from the declarations, so an access outside them is a race
// or a missing edge, not a sample's failure. The scheduler uses it in builds with
// FREEHOI_CHECK_ACCESS (Debug builds: the sanitizer build's tests run with it).
#pragma once

#include <cstdio>
#include <cstdlib>

#include "engine/system.hpp"

namespace freehoi {

class DeclaredAccess final : public ComponentAccess {
 public:
  DeclaredAccess(ComponentAccess& inner, const System& system) : inner_(inner), system_(system) {}

  EntityId id() const override { return inner_.id(); }
  void* find(ComponentTypeId type) const override {
    if (!declared(system_.reads, type) && !declared(system_.optional_reads, type) &&
        !declared(system_.writes, type))
      undeclared("reads", type);
    return inner_.find(type);
  }
  void* emplace(const ComponentInfo& info) override {
    if (!declared(system_.writes, info.type)) undeclared("writes", info.type);
    return inner_.emplace(info);
  }
  void remove(ComponentTypeId type) override {
    if (!declared(system_.writes, type)) undeclared("removes", type);
    inner_.remove(type);
  }

 private:
  static bool declared(const std::vector<const ComponentInfo*>& list, ComponentTypeId type) {
    for (const ComponentInfo* c : list)
      if (c->type == type) return true;
    return false;
  }
  [[noreturn]] void undeclared(const char* what, ComponentTypeId type) const {
    std::fprintf(stderr,
                 "freehoi: system %s %s %s without declaring it (engine/declared_access.hpp)\n",
                 system_.name.c_str(), what, component_name(type).c_str());
    std::abort();
  }

  ComponentAccess& inner_;
  const System& system_;
};

}  // namespace freehoi
