// The interface a caller films through: frame buffers to fill, handed to an encoder that overlays, encodes and
// writes them on a thread of its own (video_encoder.h, in the video module). GL-, OpenCV- and libav-free.
#pragma once

#include <stdexcept>
#include <string>

#include "render/image.h"
#include "render/overlay_data.h"

namespace gso::render {

// Encoding failed after the file was opened (on the encoder thread, or while closing the file). The message
// names the file, the frame and the cause (libav's text for the error, e.g. "No space left on device"); the
// partial file is already removed when it is thrown.
class VideoEncoderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One frame in flight: the rendered picture and, when `draw_overlay` is set, the overlay the encoder thread
// draws into it before encoding.
struct VideoFrame {
  Image image;
  OverlayData overlay;
  bool draw_overlay = false;
};

// The file an encoder writes before it is whole and renamed to `path`: "video.mp4" is written as "video.mp4.tmp".
inline std::string partialVideoPath(const std::string& path) { return path + ".tmp"; }

class VideoWriter {
 public:
  // Without finish(): stops encoding and deletes the partial file.
  virtual ~VideoWriter() = default;

  // A free frame buffer with `image` sized to the opened size, for the caller to fill and submit(); blocks
  // while the encoder's frames in flight are all taken. Throws VideoEncoderError once encoding has failed.
  virtual VideoFrame& acquire() = 0;
  // Queues a buffer returned by acquire(). Throws VideoEncoderError once encoding has failed.
  virtual void submit(VideoFrame& frame) = 0;
  // Drains the queue, writes and closes the file, reads it back and renames it into place. Throws
  // VideoEncoderError if any of that failed, UserError if nothing was encoded or the rename fails; no file is left
  // in either case.
  virtual void finish() = 0;
  // Stops without producing a file (also what the destructor does).
  virtual void abort() = 0;

  virtual const std::string& path() const = 0;
  virtual const std::string& codec() const = 0;  // the codec actually used, after any fallback
  virtual int framesWritten() const = 0;
};

}  // namespace gso::render
