#include "render/video_encoder.h"
#include "render/overlay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <signal.h>
#include <sys/resource.h>

#include "core/error.h"
#include "render/golden.h"
#include "support/test_files.h"

namespace gso::render {
namespace {
namespace fs = std::filesystem;

std::string tempDir() {
  const fs::path d = fs::path(GSO_BINARY_DIR) / "video-encoder-test";
  fs::create_directories(d);
  return d.string();
}

// A shell command's standard output without its trailing line breaks.
std::string run(const std::string& cmd) {
  std::string out = testing_support::runCommand(cmd).output;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

Image testFrame(int w, int h, int k) {
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<uint8_t>(x + 4 * k);
      p[1] = static_cast<uint8_t>(y);
      p[2] = static_cast<uint8_t>(((x / 16 + y / 16 + k) % 2) * 200);
    }
  }
  return img;
}

EncoderParams params(const std::string& codec) {
  EncoderParams p;
  p.codec = codec == "mp4v" ? Codec::Mp4v : Codec::Avc1;
  return p;
}

std::string errorOf(const std::string& path, double fps, int w, int h, const EncoderParams& p = {}) {
  try {
    VideoEncoder e(path, fps, w, h, p);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

class VideoEncoderCodec : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(VideoEncoderCodec, AllFramesAndDurationReadBack) {
  const auto [codec, ffprobe_name] = GetParam();
  const int n = 45, w = 160, h = 96;
  const double fps = 15.0;
  const std::string path = tempDir() + "/frames_" + codec + ".mp4";
  fs::remove(path);
  {
    VideoEncoder enc(path, fps, w, h, params(codec));
    EXPECT_EQ(enc.codec(), codec);
    for (int k = 0; k < n; ++k) enc.push(testFrame(w, h, k));
    EXPECT_TRUE(fs::exists(enc.partialPath()));
    EXPECT_FALSE(fs::exists(path)) << "the final name must not appear before finish()";
    enc.finish();
    EXPECT_EQ(enc.framesWritten(), n);
    EXPECT_FALSE(fs::exists(enc.partialPath()));
  }
  ASSERT_TRUE(fs::exists(path));
  const std::string stream =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=nb_read_frames,codec_name -of csv=p=0 '" +
          path + "'");
  EXPECT_EQ(stream, std::string(ffprobe_name) + "," + std::to_string(n));
  // Browser-playable: 4:2:0 chroma, BT.709 tags, and the index (moov) before the media data (faststart).
  EXPECT_EQ(
      run("ffprobe -v error -select_streams v:0 -show_entries stream=pix_fmt,color_space -of csv=p=0 '" + path + "'"),
      "yuv420p,bt709");
  EXPECT_TRUE(testing_support::mp4IndexBeforeData(path));
  const double duration = std::stod(run("ffprobe -v error -show_entries format=duration -of csv=p=0 '" + path + "'"));
  // The container stores time in ticks and rounds the last frame's duration; one frame (1/fps) is the
  // resolution we can claim.
  EXPECT_NEAR(duration, n / fps, 1.0 / fps);
}

INSTANTIATE_TEST_SUITE_P(Codecs, VideoEncoderCodec,
                         ::testing::Values(std::pair{"avc1", "h264"}, std::pair{"mp4v", "mpeg4"}),
                         [](const auto& info) { return std::string(info.param.first); });

TEST(VideoEncoder, DestroyedWithoutFinishLeavesNoFile) {
  const std::string path = tempDir() + "/aborted.mp4";
  fs::remove(path);
  std::string partial;
  {
    VideoEncoder enc(path, 30, 64, 48);
    partial = enc.partialPath();
    for (int k = 0; k < 10; ++k) enc.push(testFrame(64, 48, k));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_EQ(partial, tempDir() + "/aborted.mp4.tmp");
}

TEST(VideoEncoder, FinishWithoutFramesFailsAndLeavesNoFile) {
  const std::string path = tempDir() + "/empty.mp4";
  fs::remove(path);
  VideoEncoder enc(path, 30, 64, 48);
  EXPECT_THROW(enc.finish(), UserError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(enc.partialPath()));
}

TEST(VideoEncoder, BadInputNamesTheProblem) {
  const std::string ok = tempDir() + "/bad.mp4";
  EncoderParams bad;
  bad.preset = "warp";
  EXPECT_EQ(errorOf(ok, 30, 64, 48, bad),
            "video: preset = 'warp' is unknown (expected one of ultrafast, superfast, veryfast, faster, fast, medium, "
            "slow, slower, veryslow)");
  bad = {};
  bad.crf = 52;
  EXPECT_EQ(errorOf(ok, 30, 64, 48, bad), "video: crf = 52 is out of range [0, 51]");
  bad = {};
  bad.keyframe_interval = 0;
  EXPECT_EQ(errorOf(ok, 30, 64, 48, bad), "video: keyframe_interval = 0 s is out of range (0, 60]");
  bad = {};
  bad.threads = 0;
  EXPECT_EQ(errorOf(ok, 30, 64, 48, bad), "video: encoder_threads = 0 is out of range [1, 16]");
  EXPECT_EQ(errorOf(ok, 30, 0, 0), "video: resolution 0x0 is out of range [16, 7680] x [16, 4320]");
  EXPECT_EQ(errorOf(ok, 30, 100000, 720), "video: resolution 100000x720 is out of range [16, 7680] x [16, 4320]");
  EXPECT_EQ(errorOf(ok, 30, 65, 48), "video: resolution 65x48 must be even in both directions (4:2:0 chroma)");
  EXPECT_EQ(errorOf(ok, 0, 64, 48), "video: fps = 0 is out of range (0, 240]");
  EXPECT_EQ(errorOf("/nonexistent-gso-dir/out.mp4", 30, 64, 48),
            "video: cannot write '/nonexistent-gso-dir/out.mp4': directory '/nonexistent-gso-dir' does not exist");
  const std::string file_as_dir = tempDir() + "/plain-file";
  { std::ofstream(file_as_dir) << "x"; }
  EXPECT_EQ(errorOf(file_as_dir + "/out.mp4", 30, 64, 48),
            "video: cannot write '" + file_as_dir + "/out.mp4': directory '" + file_as_dir + "' does not exist");
  const std::string dir_mp4 = tempDir() + "/dir.mp4";
  fs::create_directories(dir_mp4);
  EXPECT_EQ(errorOf(dir_mp4, 30, 64, 48), "video: cannot write '" + dir_mp4 + "': it is a directory");
  EXPECT_EQ(errorOf(tempDir() + "/noext", 30, 64, 48), "video: path '" + tempDir() +
                                                           "/noext' needs a file name with an extension such as .mp4 "
                                                           "(the extension selects the container)");
  EXPECT_FALSE(fs::exists(ok));
}

// A writer failing on the encoder thread (frame 3 of 40) must reach the caller as VideoEncoderError from push(),
// promptly: frames 0-2 are written, frame 3 fails, at most kQueueDepth more can be queued before it is noticed.
TEST(VideoEncoder, AFailureOnTheEncoderThreadReachesPushAndLeavesNoFile) {
  const std::string path = tempDir() + "/thread_fails.mp4";
  fs::remove(path);
  VideoEncoder enc(path, 30, 64, 48, params("mp4v"), [](int k) {
    if (k == 3) throw std::runtime_error("disk on fire");
  });
  const std::string partial = enc.partialPath();
  const std::string expected = "video: encoding frame 3 into '" + path + "' failed: disk on fire";
  int accepted = 0;
  std::string message;
  try {
    for (; accepted < 40; ++accepted) enc.push(testFrame(64, 48, accepted));
  } catch (const VideoEncoderError& e) {
    message = e.what();
  }
  EXPECT_EQ(message, expected);
  EXPECT_LE(accepted, 3 + 1 + static_cast<int>(VideoEncoder::kQueueDepth));
  EXPECT_EQ(enc.framesWritten(), 3);
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(path));
  // A caller that finishes anyway gets the same error, not a file.
  try {
    enc.finish();
    ADD_FAILURE() << "finish() after a failed encode succeeded";
  } catch (const VideoEncoderError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
  EXPECT_FALSE(fs::exists(path));
}

// Failing on the last frame: every push has been accepted, so finish() reports it; a non-std exception too.
TEST(VideoEncoder, AFailureOnTheLastFrameReachesFinishAndLeavesNoFile) {
  const std::string path = tempDir() + "/last_fails.mp4";
  fs::remove(path);
  VideoEncoder enc(path, 30, 64, 48, params("avc1"), [](int k) {
    if (k == 4) throw 42;
  });
  for (int k = 0; k < 5; ++k) enc.push(testFrame(64, 48, k));
  try {
    enc.finish();
    ADD_FAILURE() << "finish() succeeded";
  } catch (const VideoEncoderError& e) {
    EXPECT_EQ(std::string(e.what()), "video: encoding frame 4 into '" + path + "' failed: unknown exception");
  }
  EXPECT_FALSE(fs::exists(enc.partialPath()));
  EXPECT_FALSE(fs::exists(path));
}

TEST(VideoEncoder, WrongFrameSizeIsRejected) {
  VideoEncoder enc(tempDir() + "/size.mp4", 30, 64, 48);
  EXPECT_THROW(enc.push(Image(32, 32)), std::invalid_argument);
}

// Pixels that do not compress: enough bytes per frame to hit a small file-size limit quickly.
Image noiseFrame(int w, int h, unsigned seed) {
  Image img(w, h);
  for (auto& b : img.rgb) {
    seed = seed * 1103515245u + 12345u;
    b = static_cast<uint8_t>(seed >> 24);
  }
  return img;
}

std::string encodeFrames(const std::string& path, const EncoderParams& p, int n, double fps = 15.0) {
  VideoEncoder enc(path, fps, 160, 96, p);
  for (int k = 0; k < n; ++k) enc.push(testFrame(160, 96, k));
  enc.finish();
  return path;
}

// Each video.* encoder key must change the file the way it says: the preset picks the H.264 profile
// (ultrafast has no CABAC or B-frames: Constrained Baseline; superfast: High), the rate factor the size, the
// keyframe interval where the keyframes are.
TEST(VideoEncoder, TheSettingsReachTheEncoder) {
  const std::string d = tempDir();
  auto probe = [&](const std::string& file, const std::string& entries) {
    return run("ffprobe -v error -select_streams v:0 -show_entries " + entries + " -of csv=p=0 '" + file + "'");
  };
  EncoderParams p;
  p.preset = "ultrafast";
  EXPECT_EQ(probe(encodeFrames(d + "/ultrafast.mp4", p, 20), "stream=profile"), "Constrained Baseline");
  p.preset = "superfast";
  EXPECT_EQ(probe(encodeFrames(d + "/superfast.mp4", p, 20), "stream=profile"), "High");

  p = {};
  p.crf = 10;
  const auto fine = fs::file_size(encodeFrames(d + "/crf10.mp4", p, 20));
  p.crf = 40;
  const auto coarse = fs::file_size(encodeFrames(d + "/crf40.mp4", p, 20));
  EXPECT_GT(fine, 2 * coarse) << "crf 10 should make a much larger file than crf 40";

  // 45 frames at 15 fps with a keyframe every second: keyframes at frames 0, 15 and 30.
  p = {};
  p.keyframe_interval = 1.0;
  const std::string flags = probe(encodeFrames(d + "/gop.mp4", p, 45), "packet=flags");
  std::vector<int> keyframes;
  std::istringstream lines(flags);
  std::string line;
  for (int k = 0; std::getline(lines, line); ++k) {
    if (line.find('K') != std::string::npos) keyframes.push_back(k);
  }
  EXPECT_EQ(keyframes, (std::vector<int>{0, 15, 30})) << flags;
}

// The same frames give the same file, byte for byte: no time stamps or library versions in it, and a
// fixed thread count (the default) for the encoder's decisions.
TEST(VideoEncoder, TheSameFramesGiveTheSameFile) {
  const std::string d = tempDir();
  const std::string a = testing_support::readFile(encodeFrames(d + "/same_a.mp4", {}, 30));
  const std::string b = testing_support::readFile(encodeFrames(d + "/same_b.mp4", {}, 30));
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "two encodes of the same frames differ";
}

// Drawing the overlay on the encoder thread (submit with draw_overlay) gives the frames drawing it before
// push() gives: where the work happens does not change a pixel.
TEST(VideoEncoder, TheOverlayDrawnOnTheEncoderThreadIsTheOverlayDrawnBefore) {
  const std::string d = tempDir();
  const int w = 320, h = 240, n = 12;
  OverlayData od = goldenOverlayData();
  {
    VideoEncoder enc(d + "/overlay_before.mp4", 15, w, h);
    for (int k = 0; k < n; ++k) {
      Image img = testFrame(w, h, k);
      od.t_now = 20.0 + k;
      drawOverlay(img, od);
      enc.push(img);
    }
    enc.finish();
  }
  {
    VideoEncoder enc(d + "/overlay_thread.mp4", 15, w, h);
    for (int k = 0; k < n; ++k) {
      VideoFrame& f = enc.acquire();
      f.image = testFrame(w, h, k);
      f.overlay = od;
      f.overlay.t_now = 20.0 + k;
      f.draw_overlay = true;
      enc.submit(f);
    }
    enc.finish();
  }
  const std::string before = testing_support::decodedFrameHashes(d + "/overlay_before.mp4");
  EXPECT_EQ(std::count(before.begin(), before.end(), '\n'), n);
  EXPECT_EQ(before, testing_support::decodedFrameHashes(d + "/overlay_thread.mp4"));
}

// A write that fails (here: the file-size limit, EFBIG, standing in for a full disk) is reported with the
// system's reason, and neither the partial file nor the final one is left.
TEST(VideoEncoder, AFailedWriteIsReportedWithItsCauseAndLeavesNoFile) {
  const std::string path = tempDir() + "/too_large.mp4";
  fs::remove(path);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = signal(SIGXFSZ, SIG_IGN);  // else the kernel ends the process at the limit
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message, partial;
  try {
    EncoderParams p;
    p.crf = 0;
    VideoEncoder enc(path, 15, 160, 96, p);
    partial = enc.partialPath();
    for (int k = 0; k < 100; ++k) enc.push(noiseFrame(160, 96, static_cast<unsigned>(k)));
    enc.finish();
  } catch (const VideoEncoderError& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, previous);
  EXPECT_THAT(message, ::testing::HasSubstr("File too large")) << message;
  EXPECT_THAT(message, ::testing::HasSubstr(path));
  EXPECT_FALSE(partial.empty());
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace gso::render
