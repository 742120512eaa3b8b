// A shared library opened at run time (dlopen), for the dependencies that only some commands
// need and whose loading every command would otherwise pay at start-up: GDAL (src/io) and
// Embree (src/spatial). Each keeps its functions in a table of pointers typed by decltype of the
// library's own prototypes, filled by name from the library found at configure time.
#pragma once

#include <string>

namespace itmnav {

/// The library `soname`, opened once and kept loaded to the end of the process. Throws Error
/// naming it, what it is `needed_for`, the loader's message and `install_hint`.
void* openSharedLibrary(const char* soname, const std::string& needed_for, const std::string& install_hint);

/// Sets `fn` to the library's function `name`; Error naming both when it lacks it.
void* sharedLibrarySymbol(void* library, const char* soname, const char* name);
template <class Fn>
void resolveSymbol(void* library, const char* soname, Fn& fn, const char* name) {
  fn = reinterpret_cast<Fn>(sharedLibrarySymbol(library, soname, name));
}

}  // namespace itmnav
