// MP4 encoding through libavcodec/libavformat (libx264 for H.264) on a thread of its own, beside rendering.
//
// The caller fills frame buffers owned by the encoder (acquire(), then submit()); the encoder thread draws
// each frame's overlay, converts RGB to 4:2:0 YUV and encodes, while the caller renders the next frame. The
// buffers are allocated once, so filming allocates no frame memory per frame. Frames are encoded strictly in
// submission order and each frame's pixels depend only on what was submitted with it, so a video's content
// does not depend on timing.
//
// The file is written as <stem>.partial<ext> and renamed by finish() only after every write, the encoder's
// flush, the muxer's trailer (which moves the index to the front: "faststart") and the close have succeeded
// and the file has been read back with the expected number of frames. A failed or aborted encode never leaves
// a file under the final name, nor the partial one.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "render/image.h"
#include "render/render_params.h"
#include "render/video_writer.h"

namespace gso::render {

class VideoEncoder final : public VideoWriter {
 public:
  static constexpr size_t kQueueDepth = 4;  // frames in flight; acquire() blocks beyond that

  // Called on the encoder thread with a frame's index before that frame is encoded; an exception it throws
  // is a failure of the writer (the unit tests' fault injection; the program's own tests fail real writes).
  using WriteHook = std::function<void(int frame)>;

  // Throws UserError naming the field and value for bad encoder parameters (validate(EncoderParams)), fps
  // outside (0, 240], a size outside [16, 7680] x [16, 4320] or odd (4:2:0 chroma needs even sizes), a path
  // without an extension, or a destination that cannot be written; VideoEncoderError when libav cannot open
  // the encoder or the file. H.264 falls back to mp4v with a warning on stderr when libx264 is missing.
  VideoEncoder(const std::string& path, double fps, int width, int height, const EncoderParams& params = {},
               WriteHook hook = {});
  // Without finish(): stops the encoder thread and deletes the partial file.
  ~VideoEncoder() override;
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // A free frame buffer with `image` sized to the opened size, for the caller to fill and submit(); blocks
  // while kQueueDepth frames are in flight. Throws VideoEncoderError once the encoder thread has failed.
  VideoFrame& acquire() override;
  // Queues a buffer returned by acquire(). Throws VideoEncoderError once the encoder thread has failed.
  void submit(VideoFrame& frame) override;
  // acquire(), a copy of an RGB frame of the opened size without overlay, submit().
  void push(const Image& frame);
  // Drains the queue, flushes the encoder, writes the index, closes and reads back the file, and renames it
  // into place. Throws VideoEncoderError if any of that failed, UserError if nothing was encoded or the
  // rename fails; no file is left in either case.
  void finish() override;
  // Stops without producing a file (also what the destructor does).
  void abort() override;

  const std::string& path() const override { return path_; }
  const std::string& partialPath() const { return partial_; }
  const std::string& codec() const override { return codec_; }
  int framesWritten() const override;

 private:
  struct Libav;  // libavcodec/libavformat/libswscale state, kept out of this header

  // Throws std::invalid_argument unless `image` is the opened size (and holds that many pixels).
  void requireOpenedSize(const char* caller, const Image& image) const;
  void run();
  void stopThread();
  // Stops the thread, closes the file ignoring its errors and removes the partial file.
  void discard();
  [[noreturn]] void failWithThreadError();

  std::string path_, partial_, codec_;
  int width_, height_;
  std::unique_ptr<Libav> av_;
  WriteHook hook_;
  std::vector<std::unique_ptr<VideoFrame>> pool_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<VideoFrame*> free_, queue_;
  VideoFrame* acquired_ = nullptr;  // handed out by acquire(), not yet submitted
  bool closing_ = false;
  bool done_ = false;
  int written_ = 0;
  std::string thread_error_;  // set by the encoder thread when it fails; it then stops taking frames
};

}  // namespace gso::render
