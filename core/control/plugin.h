// A control law built outside vsbench, loaded by vsrun from a shared library named in a spec:
//   controllers: [{name: my_law, plugin: build/libmy_law.so, options: {v_max_m: 0.02}}]
//
// The library implements vs::Controller (control/controller.h) and exports exactly one C
// symbol, VSBENCH_PLUGIN_ENTRY (`vsbench_plugin_entry`), returning a vsbench_plugin that says
// which plugin ABI it was built against and how to build the controller. vsrun reads
// abi_version and layout first: a plugin built against other headers is refused with the
// spec entry's file:line:column before any episode runs (exit 2), never called.
//
// Write the entry with VSBENCH_PLUGIN below:
//   class MyLaw final : public vs::Controller { ... explicit MyLaw(const vs::ControllerOptions&) };
//   VSBENCH_PLUGIN("my_law", MyLaw)
// A constructor that throws std::exception refuses its options; the message is reported at
// the spec entry (exit 2), e.g. `throw std::invalid_argument("v_max_m must be > 0")`.
//
// Threads: vsrun builds one controller per worker thread and entry, and calls it from that
// thread only; `create` may be called from several threads at once (keep it free of shared
// mutable state). The library stays loaded until vsrun exits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "control/controller.h"

// Bumped whenever Controller, Goal, Observation, ControllerOptions, Twist or this struct change.
#define VSBENCH_PLUGIN_ABI_VERSION 3
#define VSBENCH_PLUGIN_ENTRY vsbench_plugin_entry
#define VSBENCH_PLUGIN_ENTRY_NAME "vsbench_plugin_entry"

namespace vs {
// The sizes of the types a plugin and vsrun share, packed in one number: a second guard for a
// plugin compiled with other headers or other flags (e.g. Eigen's alignment) under the same
// ABI version.
constexpr std::uint64_t plugin_layout() {
  return (std::uint64_t{sizeof(Goal)} << 48) ^ (std::uint64_t{sizeof(Observation)} << 32) ^
         (std::uint64_t{sizeof(ControllerOptions)} << 16) ^ std::uint64_t{sizeof(Twist)};
}
}  // namespace vs

extern "C" {

struct vsbench_plugin {
  int abi_version;       // VSBENCH_PLUGIN_ABI_VERSION of the headers the plugin was built with
  std::uint64_t layout;  // vs::plugin_layout() of those headers
  const char* law;       // the law's name, for messages
  // A new controller for `options` (gains, intrinsics and the entry's `options:` as params),
  // owned by the caller (deleted through Controller's virtual destructor); or nullptr with
  // the reason written to why[0 .. why_size).
  vs::Controller* (*create)(const vs::ControllerOptions* options, char* why, size_t why_size);
};

typedef const vsbench_plugin* (*vsbench_plugin_entry_fn)(void);
}

// Defines the entry point for a law class constructible from const vs::ControllerOptions&.
#define VSBENCH_PLUGIN(law_name, LawClass)                                                  \
  extern "C" __attribute__((visibility("default"))) const vsbench_plugin* VSBENCH_PLUGIN_ENTRY( \
      void) {                                                                               \
    static const vsbench_plugin p = {                                                       \
        VSBENCH_PLUGIN_ABI_VERSION, vs::plugin_layout(), law_name,                          \
        [](const vs::ControllerOptions* o, char* why, size_t why_size) -> vs::Controller* { \
          try {                                                                             \
            return new LawClass(*o);                                                        \
          } catch (const std::exception& e) {                                               \
            std::snprintf(why, why_size, "%s", e.what());                                   \
            return nullptr;                                                                 \
          }                                                                                 \
        }};                                                                                 \
    return &p;                                                                              \
  }
