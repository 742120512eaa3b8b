// The operator's console backend (`itmnav view`, `itmnav mission --serve`): serves one folder
// (a mission, an experiment's folder of missions, or a world) and the bundled page, on
// localhost by default. A world folder also takes goals: it plans the global path and runs the
// mission in the simulator, its legs appearing on the page as they finish.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <map>

#include <nlohmann/json.hpp>

#include "config.h"
#include "http_server.h"

namespace itmnav::cli::console {

class ItmCosts;

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                    ///< 0: any free port
  std::filesystem::path web_dir;      ///< the bundled page (index.html, console.js); empty: the build's
  PipelineConfig config;              ///< for the missions a world folder runs
  std::string rover_file;             ///< ditto (empty: the config's rover)
  std::uint64_t seed = 1;             ///< ditto, unless the request names one
};

/// The folder of the page bundled at build time, or ITMNAV_WEB_DIR when set. FileError when it
/// holds no index.html (the page was not built: npm missing at configure time).
std::filesystem::path defaultWebDir();

class ConsoleServer {
 public:
  ConsoleServer(std::filesystem::path root, ServerOptions options);
  ~ConsoleServer();
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;

  /// A mission being written (its files in `staging` until it ends, then in `target`), served
  /// as the folder `relative` of the root ("" for the root itself).
  void addLiveMission(const std::string& relative, const std::filesystem::path& staging, const std::filesystem::path& target);
  /// The live mission ended: its files are now in their final place.
  void liveMissionDone(const std::string& relative);

  /// Binds the port (FileError naming it when taken) and serves on a background thread.
  void start();
  /// Stops serving; a mission the console started is asked to stop and joined.
  void stop();
  std::string url() const;
  int port() const { return port_; }

 private:
  struct Live;
  void routes();
  struct WorldState;
  std::filesystem::path resolve(const std::string& relative, bool directory = false) const;
  std::shared_ptr<ItmCosts> costs(const std::string& relative);
  nlohmann::json folderJson() const;
  Point defaultStart() const;
  nlohmann::json missionJson(const std::string& relative, std::size_t since) const;
  nlohmann::json planRequest(const std::string& body);
  nlohmann::json startMission(const std::string& body);
  WorldState& world();

  std::filesystem::path root_;
  ServerOptions options_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  int port_ = 0;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<Live>> live_;
  std::map<std::string, std::shared_ptr<ItmCosts>> costs_;
  std::unique_ptr<WorldState> world_;
  std::mutex world_mutex_;
  std::thread mission_thread_;
  std::atomic<bool> mission_running_{false}, stopping_{false};
  std::string mission_path_, mission_error_;  // under mutex_
};

}  // namespace itmnav::cli::console
