#include "render/video_encoder.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/error.h"

namespace gso::render {
namespace fs = std::filesystem;
namespace {

int fourcc(const std::string& codec) { return cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]); }

std::unique_ptr<cv::VideoWriter> openWriter(const std::string& file, const std::string& codec, double fps, int w,
                                            int h) {
  auto writer = std::make_unique<cv::VideoWriter>();
  writer->open(file, cv::CAP_FFMPEG, fourcc(codec), fps, cv::Size(w, h), true);
  if (!writer->isOpened()) return nullptr;
  return writer;
}

// Read here, on the caller's thread: getenv is not safe against a concurrent setenv.
VideoEncoder::WriteHook faultFromEnvironment() {
  const char* value = std::getenv("GSO_FAULT_ENCODER_FRAME");
  if (value == nullptr || *value == '\0') return {};
  const int frame = std::atoi(value);
  return [frame, text = std::string(value)](int k) {
    if (k == frame) throw std::runtime_error("fault injected by GSO_FAULT_ENCODER_FRAME=" + text);
  };
}

}  // namespace

VideoEncoder::VideoEncoder(const std::string& path, double fps, int width, int height, const std::string& codec,
                           WriteHook hook)
    : path_(path), codec_(codec), width_(width), height_(height), hook_(std::move(hook)) {
  if (codec != "avc1" && codec != "mp4v") {
    throw UserError("video: codec = '" + codec + "' is unknown (expected avc1 or mp4v)");
  }
  if (!(fps > 0.0 && fps <= 240.0)) {
    std::ostringstream s;
    s << "video: fps = " << fps << " is out of range (0, 240]";
    throw UserError(s.str());
  }
  if (width < 16 || width > 7680 || height < 16 || height > 4320) {
    throw UserError("video: resolution " + std::to_string(width) + "x" + std::to_string(height) +
                    " is out of range [16, 7680] x [16, 4320]");
  }
  if (width % 2 != 0 || height % 2 != 0) {
    throw UserError("video: resolution " + std::to_string(width) + "x" + std::to_string(height) +
                    " must be even in both directions (4:2:0 chroma)");
  }
  const fs::path p(path);
  if (!p.has_extension() || p.stem().empty()) {
    throw UserError("video: path '" + path +
                    "' needs a file name with an extension such as .mp4 "
                    "(the extension selects the container)");
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw UserError("video: cannot write '" + path + "': directory '" + dir.string() + "' does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw UserError("video: cannot write '" + path + "': directory '" + dir.string() + "' is not writable");
  }
  if (fs::is_directory(p, ec)) throw UserError("video: cannot write '" + path + "': it is a directory");
  // The temporary keeps the real extension, because FFMPEG picks the container from it.
  partial_ = (dir / (p.stem().string() + ".partial" + p.extension().string())).string();

  writer_ = openWriter(partial_, codec_, fps, width, height);
  if (!writer_ && codec_ == "avc1") {
    std::cerr << "gso: warning: H.264 (avc1) encoder unavailable, falling back to MPEG-4 Part 2 (mp4v) for '" << path
              << "'\n";
    codec_ = "mp4v";
    writer_ = openWriter(partial_, codec_, fps, width, height);
  }
  if (!writer_) {
    std::remove(partial_.c_str());
    throw UserError("video: cannot open '" + path + "' for writing with codec " + codec_ + " through FFMPEG");
  }
  if (!hook_) hook_ = faultFromEnvironment();
  thread_ = std::thread(&VideoEncoder::run, this);
}

VideoEncoder::~VideoEncoder() { abort(); }

void VideoEncoder::push(const Image& frame) {
  if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument("VideoEncoder::push: frame is " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + ", encoder was opened at " + std::to_string(width_) +
                                "x" + std::to_string(height_));
  }
  std::unique_lock<std::mutex> lock(mutex_);
  const auto failed = [&] { return !thread_error_.empty(); };
  if (!failed() && (done_ || closing_)) throw std::logic_error("VideoEncoder::push after finish() or abort()");
  not_full_.wait(lock, [&] { return queue_.size() < kQueueDepth || closing_ || failed(); });
  if (failed()) {
    lock.unlock();
    failWithThreadError();
  }
  if (closing_) throw std::logic_error("VideoEncoder::push after finish() or abort()");
  queue_.push_back(frame);
  not_empty_.notify_one();
}

void VideoEncoder::run() {
  // Every failure ends here rather than in std::terminate: the caller learns of it from push() or finish().
  int index = 0;
  std::string error;
  try {
    cv::Mat bgr(height_, width_, CV_8UC3);
    for (;; ++index) {
      Image frame;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        not_empty_.wait(lock, [&] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;  // closing and drained
        frame = std::move(queue_.front());
        queue_.pop_front();
        not_full_.notify_one();
      }
      if (hook_) hook_(index);
      const cv::Mat rgb(height_, width_, CV_8UC3, frame.rgb.data());
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      writer_->write(bgr);
      std::lock_guard<std::mutex> lock(mutex_);
      ++written_;
    }
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception";
  }
  std::lock_guard<std::mutex> lock(mutex_);
  thread_error_ = "video: encoding frame " + std::to_string(index) + " into '" + path_ + "' failed: " + error;
  queue_.clear();
  not_full_.notify_all();
}

void VideoEncoder::stopThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  not_empty_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void VideoEncoder::discard() {
  stopThread();
  try {
    if (writer_) writer_->release();
  } catch (...) {
    // Discarding follows an error being reported (or runs in the destructor, possibly during unwinding):
    // the file is removed anyway, so a failure to close it adds nothing.
  }
  writer_.reset();
  done_ = true;
  std::remove(partial_.c_str());
}

void VideoEncoder::failWithThreadError() {
  if (!done_) discard();
  throw VideoEncoderError(thread_error_);
}

void VideoEncoder::finish() {
  if (done_) {
    if (!thread_error_.empty()) throw VideoEncoderError(thread_error_);
    return;
  }
  stopThread();
  if (!thread_error_.empty()) failWithThreadError();
  try {
    writer_->release();
  } catch (const std::exception& e) {
    thread_error_ = "video: closing '" + path_ + "' failed: " + e.what();
  }
  writer_.reset();
  done_ = true;
  if (!thread_error_.empty()) {
    std::remove(partial_.c_str());
    throw VideoEncoderError(thread_error_);
  }
  std::error_code ec;
  if (written_ == 0 || fs::file_size(partial_, ec) == 0 || ec) {
    std::remove(partial_.c_str());
    throw UserError("video: nothing was encoded into '" + path_ + "' (" + std::to_string(written_) + " frames)");
  }
  fs::rename(partial_, path_, ec);
  if (ec) {
    std::remove(partial_.c_str());
    throw UserError("video: cannot rename '" + partial_ + "' to '" + path_ + "': " + ec.message());
  }
}

void VideoEncoder::abort() {
  if (done_) return;
  {
    // Drop queued frames: an aborted encode should stop promptly, not drain.
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  not_full_.notify_all();
  discard();
}

int VideoEncoder::framesWritten() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

}  // namespace gso::render
