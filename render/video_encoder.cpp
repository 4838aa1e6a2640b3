#include "render/video_encoder.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/mathematics.h>
#include <libswscale/swscale.h>
}

#include "core/error.h"
#include "render/overlay.h"

namespace gso::render {
namespace fs = std::filesystem;
namespace {

std::string avError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof(text));
  return text;
}

// The libavcodec encoder for "avc1" (libx264) or "mp4v" (its own MPEG-4 Part 2), or nullptr.
const AVCodec* encoderFor(const std::string& codec) {
  return codec == "avc1" ? avcodec_find_encoder_by_name("libx264") : avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

// libx264 reports its settings at AV_LOG_INFO for every file; gso reports what it chose itself.
void quietLibav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

}  // namespace

struct VideoEncoder::Libav {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;

  ~Libav() {
    sws_freeContext(convert);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  [[noreturn]] static void fail(const std::string& what, int code) {
    throw VideoEncoderError(what + ": " + avError(code));
  }

  // Opens encoder and file and writes the header. `codec_name` is "avc1" or "mp4v"; throws VideoEncoderError.
  void open(const std::string& path, const std::string& codec_name, const EncoderParams& p, double fps, int w, int h) {
    const AVCodec* encoder = encoderFor(codec_name);
    if (encoder == nullptr) throw VideoEncoderError("video: libavcodec has no encoder for " + codec_name);
    // MP4 by name, not from the file's extension: the file written is the temporary (*.mp4.tmp).
    int rc = avformat_alloc_output_context2(&format, nullptr, "mp4", path.c_str());
    if (rc < 0 || format == nullptr)
      fail("video: no container for '" + path + "'", rc < 0 ? rc : AVERROR_MUXER_NOT_FOUND);
    format->flags |= AVFMT_FLAG_BITEXACT;  // no library version strings: the same frames give the same file
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(encoder);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (stream == nullptr || codec == nullptr || frame == nullptr || packet == nullptr) {
      throw VideoEncoderError("video: out of memory opening '" + path + "'");
    }
    const AVRational rate = av_d2q(fps, 100000);
    codec->width = w;
    codec->height = h;
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->time_base = av_inv_q(rate);
    codec->framerate = rate;
    codec->gop_size = std::max(1, static_cast<int>(std::lround(p.keyframe_interval * fps)));
    codec->color_range = AVCOL_RANGE_MPEG;
    codec->colorspace = AVCOL_SPC_BT709;
    codec->color_primaries = AVCOL_PRI_BT709;
    codec->color_trc = AVCOL_TRC_BT709;
    codec->thread_count = p.threads;
    codec->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* options = nullptr;
    if (codec_name == "avc1") {
      av_dict_set(&options, "preset", p.preset.c_str(), 0);
      av_dict_set_int(&options, "crf", p.crf, 0);
    } else {
      codec->flags |= AV_CODEC_FLAG_QSCALE;
      codec->global_quality = FF_QP2LAMBDA * p.mp4v_quantiser;
    }
    rc = avcodec_open2(codec, encoder, &options);
    const AVDictionaryEntry* unused = av_dict_get(options, "", nullptr, AV_DICT_IGNORE_SUFFIX);
    const std::string unused_key = unused != nullptr ? unused->key : "";
    av_dict_free(&options);
    if (rc < 0) fail("video: cannot open the " + codec_name + " encoder for '" + path + "'", rc);
    if (!unused_key.empty()) {
      throw VideoEncoderError("video: the " + codec_name + " encoder did not take the option '" + unused_key + "'");
    }
    rc = avcodec_parameters_from_context(stream->codecpar, codec);
    if (rc < 0) fail("video: stream parameters for '" + path + "'", rc);
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = rate;

    frame->format = codec->pix_fmt;
    frame->width = w;
    frame->height = h;
    rc = av_frame_get_buffer(frame, 0);
    if (rc < 0) fail("video: frame buffer for '" + path + "'", rc);
    convert =
        sws_getContext(w, h, AV_PIX_FMT_RGB24, w, h, AV_PIX_FMT_YUV420P, SWS_FAST_BILINEAR, nullptr, nullptr, nullptr);
    if (convert == nullptr) throw VideoEncoderError("video: no RGB to YUV 4:2:0 conversion for '" + path + "'");
    // Full-range RGB in, limited-range BT.709 out, as the stream is tagged. The sizes are equal, so the
    // filter only halves the chroma: the fast bilinear one takes 1.9 ms a 720p frame here, bilinear 3.3.
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(convert, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);

    rc = avio_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail("video: cannot open '" + path + "' for writing", rc);
    AVDictionary* mux = nullptr;
    av_dict_set(&mux, "movflags", "+faststart", 0);  // the index before the media data: plays while loading
    rc = avformat_write_header(format, &mux);
    av_dict_free(&mux);
    if (rc < 0) fail("video: writing the header of '" + path + "'", rc);
  }

  // Sends one frame (nullptr: flush) and writes every packet the encoder returns.
  void send(const AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) fail("encoder", rc);
    for (;;) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) fail("encoder", rc);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);  // takes the packet's reference
      if (rc < 0) fail("writing", rc);
    }
  }

  void encode(const Image& image, long long index) {
    int rc = av_frame_make_writable(frame);
    if (rc < 0) fail("frame buffer", rc);
    const uint8_t* src[1] = {image.rgb.data()};
    const int stride[1] = {3 * image.width};
    sws_scale(convert, src, stride, 0, image.height, frame->data, frame->linesize);
    frame->pts = index;
    send(frame);
  }

  // Flushes the encoder, writes the trailer (and the faststart move) and closes the file, checking each.
  void close() {
    send(nullptr);
    int rc = av_write_trailer(format);
    if (rc < 0) fail("writing the index", rc);
    rc = avio_closep(&format->pb);
    if (rc < 0) fail("closing the file", rc);
  }
};

namespace {

// Counts the video packets of a closed file: the file must read back with every frame that went in.
long long packetsInFile(const std::string& file) {
  AVFormatContext* in = nullptr;
  int rc = avformat_open_input(&in, file.c_str(), nullptr, nullptr);
  if (rc < 0) throw VideoEncoderError("reading it back: " + avError(rc));
  long long n = 0;
  AVPacket* packet = av_packet_alloc();
  while (packet != nullptr && (rc = av_read_frame(in, packet)) >= 0) {
    n += packet->stream_index == 0;
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  avformat_close_input(&in);
  if (rc != AVERROR_EOF) throw VideoEncoderError("reading it back: " + avError(rc));
  return n;
}

}  // namespace

VideoEncoder::VideoEncoder(const std::string& path, double fps, int width, int height, const EncoderParams& params,
                           WriteHook hook)
    : path_(path), codec_(codecName(params.codec)), width_(width), height_(height), hook_(std::move(hook)) {
  checkVideoSettings(fps, width, height, params);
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
  // A *.tmp, as every file gso writes before it is whole: what a killed gso leaves, the next run removes and names.
  partial_ = partialVideoPath(path);

  quietLibav();
  if (codec_ == "avc1" && encoderFor(codec_) == nullptr) {
    std::cerr << "gso: warning: H.264 (libx264) encoder unavailable, falling back to MPEG-4 Part 2 (mp4v) for '" << path
              << "'\n";
    codec_ = "mp4v";
  }
  try {
    av_ = std::make_unique<Libav>();
    av_->open(partial_, codec_, params, fps, width, height);
  } catch (...) {
    av_.reset();
    std::remove(partial_.c_str());
    throw;
  }
  for (size_t i = 0; i < kQueueDepth + 1; ++i) {
    auto f = std::make_unique<VideoFrame>();
    f->image.resize(width, height);
    free_.push_back(f.get());
    pool_.push_back(std::move(f));
  }
  thread_ = std::thread(&VideoEncoder::run, this);
}

VideoEncoder::~VideoEncoder() { abort(); }

void VideoEncoder::requireOpenedSize(const char* caller, const Image& image) const {
  if (image.width != width_ || image.height != height_ ||
      image.rgb.size() != static_cast<size_t>(width_) * height_ * 3) {
    throw std::invalid_argument(std::string("VideoEncoder::") + caller + ": frame is " + std::to_string(image.width) +
                                "x" + std::to_string(image.height) + ", encoder was opened at " +
                                std::to_string(width_) + "x" + std::to_string(height_));
  }
}

VideoFrame& VideoEncoder::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto failed = [&] { return !thread_error_.empty(); };
  if (!failed() && (done_ || closing_)) throw std::logic_error("VideoEncoder::acquire after finish() or abort()");
  if (acquired_ != nullptr) throw std::logic_error("VideoEncoder::acquire twice without submit()");
  not_full_.wait(lock, [&] { return !free_.empty() || closing_ || failed(); });
  if (failed()) {
    lock.unlock();
    failWithThreadError();
  }
  if (closing_) throw std::logic_error("VideoEncoder::acquire after finish() or abort()");
  acquired_ = free_.front();
  free_.pop_front();
  acquired_->draw_overlay = false;
  return *acquired_;
}

void VideoEncoder::submit(VideoFrame& frame) {
  requireOpenedSize("submit", frame.image);
  std::unique_lock<std::mutex> lock(mutex_);
  if (&frame != acquired_) throw std::logic_error("VideoEncoder::submit of a frame not from acquire()");
  acquired_ = nullptr;
  if (!thread_error_.empty()) {
    free_.push_back(&frame);
    lock.unlock();
    failWithThreadError();
  }
  queue_.push_back(&frame);
  not_empty_.notify_one();
}

void VideoEncoder::push(const Image& frame) {
  requireOpenedSize("push", frame);
  VideoFrame& f = acquire();
  f.image.rgb = frame.rgb;
  submit(f);
}

void VideoEncoder::run() {
  // Every failure ends here rather than in std::terminate: the caller learns of it from acquire(), submit()
  // or finish().
  int index = 0;
  std::string error;
  try {
    for (;; ++index) {
      VideoFrame* frame = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        not_empty_.wait(lock, [&] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;  // closing and drained
        frame = queue_.front();
        queue_.pop_front();
      }
      if (hook_) hook_(index);
      if (frame->draw_overlay) drawOverlay(frame->image, frame->overlay);
      av_->encode(frame->image, index);
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(frame);
      ++written_;
      not_full_.notify_one();
    }
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception";
  }
  std::lock_guard<std::mutex> lock(mutex_);
  thread_error_ = "video: encoding frame " + std::to_string(index) + " into '" + path_ + "' failed: " + error;
  while (!queue_.empty()) {
    free_.push_back(queue_.front());
    queue_.pop_front();
  }
  not_full_.notify_all();
}

void VideoEncoder::stopThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  not_empty_.notify_all();
  not_full_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void VideoEncoder::discard() {
  stopThread();
  av_.reset();  // closes the file without a trailer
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
  if (written_ == 0) {
    discard();
    throw UserError("video: nothing was encoded into '" + path_ + "' (0 frames)");
  }
  try {
    av_->close();
    av_.reset();
    const long long n = packetsInFile(partial_);
    if (n != written_) {
      throw VideoEncoderError("reading it back gave " + std::to_string(n) + " frames, " + std::to_string(written_) +
                              " were encoded");
    }
  } catch (const std::exception& e) {
    thread_error_ = "video: finishing '" + path_ + "' failed: " + e.what();
    discard();
    throw VideoEncoderError(thread_error_);
  }
  done_ = true;
  std::error_code ec;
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
    while (!queue_.empty()) {
      free_.push_back(queue_.front());
      queue_.pop_front();
    }
  }
  not_full_.notify_all();
  discard();
}

int VideoEncoder::framesWritten() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

}  // namespace gso::render
