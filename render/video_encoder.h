// MP4 encoding through OpenCV's FFMPEG backend on a thread of its own, beside rendering.
// The file is written as <stem>.partial<ext> and renamed by finish(), so a failed or aborted encode never
// leaves a file that looks complete.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "render/image.h"

namespace cv {
class VideoWriter;
}

namespace gso::render {

// Encoding failed after the file was opened (on the encoder thread, or while closing the file). The message
// names the file, the frame and the cause; the partial file is already removed when it is thrown.
class VideoEncoderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class VideoEncoder {
 public:
  static constexpr size_t kQueueDepth = 4;  // frames in flight; push() blocks beyond that

  // Called on the encoder thread with a frame's index before that frame is written; an exception it throws
  // is a failure of the writer. Fault injection for the tests of error reporting: the environment variable
  // GSO_FAULT_ENCODER_FRAME=k installs a hook failing at frame k, for end-to-end tests of the gso program.
  using WriteHook = std::function<void(int frame)>;

  // codec: "avc1" (H.264; falls back to "mp4v" with a warning on stderr when unavailable) or "mp4v".
  // Throws UserError naming the field and value for an unknown codec, fps outside (0, 240], a size outside
  // [16, 7680] x [16, 4320] or odd (4:2:0 chroma needs even sizes), a path without an extension, or a
  // destination that cannot be written.
  VideoEncoder(const std::string& path, double fps, int width, int height, const std::string& codec = "avc1",
               WriteHook hook = {});
  // Without finish(): stops the encoder thread and deletes the partial file.
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Queues a copy of an RGB frame of the opened size; the RGB -> BGR conversion happens on the encoder
  // thread. Throws VideoEncoderError once the encoder thread has failed (on this or a later push).
  void push(const Image& frame);
  // Drains the queue, closes the file and renames it into place. Throws VideoEncoderError if encoding
  // failed, UserError if nothing was encoded or the rename fails; no file is left in either case.
  void finish();
  // Stops without producing a file (also what the destructor does).
  void abort();

  const std::string& path() const { return path_; }
  const std::string& partialPath() const { return partial_; }
  const std::string& codec() const { return codec_; }  // the codec actually used, after any fallback
  int framesWritten() const;

 private:
  void run();
  void stopThread();
  // Stops the thread, closes the writer and removes the partial file, then throws the thread's error.
  // Stops the thread, closes the writer ignoring its errors and removes the partial file.
  void discard();
  [[noreturn]] void failWithThreadError();

  std::string path_, partial_, codec_;
  int width_, height_;
  std::unique_ptr<cv::VideoWriter> writer_;
  WriteHook hook_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<Image> queue_;
  bool closing_ = false;
  bool done_ = false;
  int written_ = 0;
  std::string thread_error_;  // set by the encoder thread when it fails; it then stops taking frames
};

}  // namespace gso::render
