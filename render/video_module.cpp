#include "render/video_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>

#include "core/quote.h"
#include "core/version.h"
#include "render/video_interface.h"

namespace gso::render {

namespace {

namespace fs = std::filesystem;

std::string listed(const std::vector<std::string>& places) {
  return places.empty() ? "(no place is known: the program's own path cannot be read)" : quotePlaces(places);
}

// A module that is refused stays loaded, unused: its libraries' initialisers have run, and unloading them (OpenCV,
// Mesa) is less safe than leaving them. The process is about to exit 4, or a Python caller goes on without it.
[[noreturn]] void refuse(const std::string& what) { throw VideoModuleError(what); }

const VideoApi& open(const std::string& file) {
  const std::string where = "the video module '" + file + "'";
  // RTLD_NOW: a missing library or symbol of the module is reported here, not in the middle of a video.
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    throw VideoModuleError(where + " cannot be loaded: " + (why != nullptr ? why : "dlopen failed"));
  }
  ::dlerror();
  void* entry = ::dlsym(handle, kVideoApiSymbol);
  if (entry == nullptr) refuse(where + " is not gso's: it has no function " + kVideoApiSymbol);
  const VideoApi* api = reinterpret_cast<VideoApiEntry>(entry)();
  if (api == nullptr) refuse(where + " returned no interface");
  if (api->version != kVideoApiVersion || api->interface == nullptr ||
      std::string(api->interface) != kVideoInterfaceHash) {
    refuse(where + " has interface version " + std::to_string(api->version) + " (" +
           (api->interface != nullptr ? std::string(api->interface).substr(0, 12) : "no fingerprint") +
           "), this gso needs version " + std::to_string(kVideoApiVersion) + " (" +
           std::string(kVideoInterfaceHash).substr(0, 12) +
           "): it was built from other sources; rebuild or reinstall gso");
  }
  if (std::string(api->build) != kGitDescribe) {
    refuse(where + " was built from gso " + api->build + ", this gso is " + kGitDescribe +
           ": rebuild or reinstall gso");
  }
  return *api;
}

}  // namespace

std::string findVideoModule(const std::vector<std::string>& places) {
  for (const std::string& p : places) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
  }
  return {};
}

const VideoApi& loadVideoModule(const std::vector<std::string>& places) {
  static std::mutex mutex;
  static const VideoApi* loaded = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded != nullptr) return *loaded;
  const std::string file = findVideoModule(places);
  if (file.empty()) {
    throw VideoModuleError("filming needs the video module " + std::string(kVideoModuleFile) +
                           ", which is not installed: looked for " + listed(places));
  }
  loaded = &open(file);
  return *loaded;
}

}  // namespace gso::render
