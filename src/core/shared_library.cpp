#include "itmnav/core/shared_library.h"

#include <dlfcn.h>

#include "itmnav/core/errors.h"

namespace itmnav {

void* openSharedLibrary(const char* soname, const std::string& needed_for, const std::string& install_hint) {
  void* library = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    const char* why = dlerror();
    throw Error(std::string("cannot load ") + soname + ", needed " + needed_for + ": " + (why ? why : "unknown reason") + "; " +
                install_hint);
  }
  return library;
}

void* sharedLibrarySymbol(void* library, const char* soname, const char* name) {
  void* symbol = dlsym(library, name);
  if (!symbol) throw Error(std::string(soname) + " lacks " + name + ": not the version itmnav was built against");
  return symbol;
}

}  // namespace itmnav
