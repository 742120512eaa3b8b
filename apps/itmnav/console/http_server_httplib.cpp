// libitmnav_http.so: the console's HttpServer over cpp-httplib. Links nothing of itmnav.
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "http_server.h"

namespace itmnav::cli::console {
namespace {

class HttplibServer final : public HttpServer {
 public:
  void Get(const std::string& pattern, HttpHandler handler) override { server_.Get(pattern, wrap(std::move(handler))); }
  void Post(const std::string& pattern, HttpHandler handler) override { server_.Post(pattern, wrap(std::move(handler))); }
  void set_payload_max_length(std::size_t bytes) override { server_.set_payload_max_length(bytes); }
  int bind_to_any_port(const std::string& host) override { return server_.bind_to_any_port(host); }
  bool bind_to_port(const std::string& host, int port) override { return server_.bind_to_port(host, port); }
  // httplib's stop() does nothing until the listening loop has begun, and the loop then runs on
  // for ever: a stop right after the start (a SIGTERM on a loaded machine) was lost. So a stop
  // before the loop keeps it from starting, and a stop after it waits for the loop to begin.
  void listen_after_bind() override {
    started_ = true;
    if (!stop_requested_) server_.listen_after_bind();
    ended_ = true;
  }
  void stop() override {
    stop_requested_ = true;
    if (!started_) return;  // the loop, if ever called, will see stop_requested_
    while (!server_.is_running() && !ended_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    server_.stop();
  }

 private:
  static httplib::Server::Handler wrap(HttpHandler handler) {
    return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
      HttpRequest request;
      for (const auto& m : req.matches) request.matches.push_back(m.str());
      for (const auto& [name, value] : req.params) request.params.emplace(name, value);
      request.body = req.body;
      HttpResponse response;
      try {
        handler(request, response);
      } catch (...) {
        res.status = 500;
        return;
      }
      res.status = response.status;
      if (!response.content_type.empty() || !response.body.empty()) res.set_content(response.body, response.content_type.c_str());
    };
  }

  httplib::Server server_;
  std::atomic<bool> started_{false}, stop_requested_{false}, ended_{false};
};

}  // namespace
}  // namespace itmnav::cli::console

extern "C" __attribute__((visibility("default"))) itmnav::cli::console::HttpServer* itmnav_http_server_create() {
  return new itmnav::cli::console::HttplibServer();
}
