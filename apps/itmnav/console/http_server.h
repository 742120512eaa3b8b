// The console's HTTP transport, behind an interface so that `itmnav` does not link an HTTP
// library: cpp-httplib (Debian's build pulls in OpenSSL, zlib and brotli, whose start-up costs
// every command about 6 ms) lives in the module libitmnav_http.so, loaded by `itmnav view` and
// `itmnav mission --serve` on first use.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace itmnav::cli::console {

struct HttpRequest {
  std::vector<std::string> matches;          ///< the route pattern's match and its groups
  std::map<std::string, std::string> params;  ///< query parameters (the first of a repeated name)
  std::string body;

  bool has_param(const std::string& name) const { return params.count(name) != 0; }
  std::string get_param_value(const std::string& name) const {
    const auto it = params.find(name);
    return it == params.end() ? std::string() : it->second;
  }
};

struct HttpResponse {
  int status = 200;
  std::string body, content_type;
  void set_content(std::string content, std::string type) {
    body = std::move(content);
    content_type = std::move(type);
  }
};

/// Handlers must not throw: the server answers 500 to one that does, with no body.
using HttpHandler = std::function<void(const HttpRequest&, HttpResponse&)>;

class HttpServer {
 public:
  virtual ~HttpServer() = default;
  /// Routes; `pattern` is an ECMAScript regular expression matched against the whole path.
  virtual void Get(const std::string& pattern, HttpHandler handler) = 0;
  virtual void Post(const std::string& pattern, HttpHandler handler) = 0;
  virtual void set_payload_max_length(std::size_t bytes) = 0;
  /// The port bound, or -1.
  virtual int bind_to_any_port(const std::string& host) = 0;
  virtual bool bind_to_port(const std::string& host, int port) = 0;
  /// Serves until stop(); call after a successful bind.
  virtual void listen_after_bind() = 0;
  virtual void stop() = 0;
};

/// A new server from libitmnav_http.so ($ITMNAV_HTTP_MODULE when set, else beside the
/// executable, else in the install's <libdir>/itmnav found from the executable's folder). Error naming the paths tried when it cannot load.
std::unique_ptr<HttpServer> makeHttpServer();

/// The module's one entry point (C linkage, so that dlsym finds it by this name).
using HttpServerFactory = HttpServer* (*)();
inline constexpr const char* kHttpServerFactorySymbol = "itmnav_http_server_create";

}  // namespace itmnav::cli::console
