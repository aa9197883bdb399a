#pragma once
// The project's shared modules, loaded at run time only by the code that needs them: the GL
// backend (phong-render --backend gl), Assimp (a scene or an import with a model file) and
// Embree (a render with a triangle mesh). A program that needs none of them maps none of
// their libraries: `phong-render --backend cpu` on a scene of builtins loads no Qt, no GL,
// no Assimp and no Embree.
#include <string>

namespace core {

/// A loaded module, or why there is none.
struct RuntimeModule
{
    void *handle = nullptr;  ///< dlopen()'s handle; never closed
    std::string problem;     ///< empty when loaded: else the path tried and the loader's reason
    explicit operator bool() const { return handle != nullptr; }
    /// The named entry point, or nullptr.
    void *symbol(const char *name) const;
};

/// The folder the project's modules are loaded from: <folder of /proc/self/exe>/../lib, as
/// build/bin and build/lib lie, and DIR/bin and DIR/lib after `cmake --install`.
std::string runtimeModuleDirectory();

/// lib<name>.so from runtimeModuleDirectory() (also <name>.so), loaded once per process with
/// RTLD_NOW | RTLD_LOCAL; later calls return the same result, from any thread.
const RuntimeModule &loadRuntimeModule(const std::string &name);

}  // namespace core
