#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "http_server.h"
#include "itmnav/core/errors.h"

#ifndef ITMNAV_HTTP_FROM_BIN
#define ITMNAV_HTTP_FROM_BIN "../lib/itmnav"
#endif

namespace itmnav::cli::console {
namespace {

namespace fs = std::filesystem;
constexpr const char* kModuleName = "libitmnav_http.so";

std::vector<fs::path> candidates() {
  std::vector<fs::path> paths;
  if (const char* env = std::getenv("ITMNAV_HTTP_MODULE"); env && *env) paths.emplace_back(env);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(self.parent_path() / kModuleName);                                            // the build tree
    paths.push_back((self.parent_path() / ITMNAV_HTTP_FROM_BIN / kModuleName).lexically_normal());  // an install
  }
  return paths;
}

HttpServerFactory load() {
  std::string tried;
  for (const fs::path& path : candidates()) {
    // Kept loaded to the end of the process: servers made from it may outlive any one caller.
    if (void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (void* symbol = dlsym(lib, kHttpServerFactorySymbol)) return reinterpret_cast<HttpServerFactory>(symbol);
      throw Error(path.string() + " lacks " + kHttpServerFactorySymbol + ": not itmnav's HTTP module");
    }
    const char* why = dlerror();
    tried += "\n  " + path.string() + ": " + (why ? why : "cannot load");
  }
  throw Error(std::string("cannot load the console's HTTP module ") + kModuleName + " (built and installed with itmnav); tried:" + tried);
}

}  // namespace

std::unique_ptr<HttpServer> makeHttpServer() {
  static std::once_flag once;
  static HttpServerFactory factory = nullptr;
  std::call_once(once, [] { factory = load(); });
  return std::unique_ptr<HttpServer>(factory());
}

}  // namespace itmnav::cli::console
