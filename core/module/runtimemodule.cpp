#include "core/module/runtimemodule.h"

#include <dlfcn.h>
#include <unistd.h>

#include <map>
#include <mutex>
#include <vector>

namespace core {

void *RuntimeModule::symbol(const char *name) const
{
    return handle ? dlsym(handle, name) : nullptr;
}

std::string runtimeModuleDirectory()
{
    std::vector<char> buf(4096);
    const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
    if (n <= 0)
        return "../lib";
    std::string exe(buf.data(), size_t(n));
    const size_t slash = exe.find_last_of('/');
    return (slash == std::string::npos ? std::string(".") : exe.substr(0, slash)) + "/../lib";
}

const RuntimeModule &loadRuntimeModule(const std::string &name)
{
    static std::mutex mutex;
    static std::map<std::string, RuntimeModule> loaded;  // never destroyed before exit
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = loaded.find(name);
    if (found != loaded.end())
        return found->second;
    RuntimeModule m;
    const std::string dir = runtimeModuleDirectory() + "/";
    // CMake gives a MODULE library the platform prefix: lib<name>.so; <name>.so also counts.
    std::string firstError;
    for (const std::string &file : {"lib" + name + ".so", name + ".so"}) {
        m.handle = dlopen((dir + file).c_str(), RTLD_NOW | RTLD_LOCAL);
        if (m.handle)
            break;
        const char *why = dlerror();
        if (firstError.empty())
            firstError = why ? why : dir + file + ": cannot be loaded";
    }
    if (!m.handle)
        m.problem = firstError;
    return loaded.emplace(name, std::move(m)).first->second;
}

}  // namespace core
