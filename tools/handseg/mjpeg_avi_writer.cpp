#include "mjpeg_avi_writer.hpp"

#include <opencv2/imgcodecs.hpp>

#include "handseg/core/error.hpp"

namespace handseg::cli {
namespace {

// Where the header's sizes and counts lie (RIFF AVI with one MJPG stream; little-endian).
constexpr std::streamoff kRiffSize = 4, kAvihTotalFrames = 48, kStrhLength = 140, kMoviSize = 216,
                         kMoviTag = 220;
constexpr std::uint32_t kHeaderBytes = 224;

}  // namespace

MjpegAviWriter::MjpegAviWriter(const std::filesystem::path& path, cv::Size size, int fps)
    : path_(path), temporary_(path.string() + ".part"), size_(size) {
  if (size.width <= 0 || size.height <= 0 || fps <= 0)
    detail::fail(path.string(), ": a video needs frames and a frame rate");
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) detail::fail(path.string(), ": cannot write a video here");
  const auto w = static_cast<std::uint32_t>(size.width),
             h = static_cast<std::uint32_t>(size.height);
  auto tag = [this](const char* t) { out_.write(t, 4); };
  tag("RIFF"), put32(0), tag("AVI ");
  tag("LIST"), put32(192), tag("hdrl");
  tag("avih"), put32(56);
  for (std::uint32_t v : {1000000u / static_cast<std::uint32_t>(fps), 0u, 0u,
                          0x10u /* has an index */, 0u, 0u, 1u, w * h * 3, w, h, 0u, 0u, 0u, 0u})
    put32(v);
  tag("LIST"), put32(116), tag("strl");
  tag("strh"), put32(56), tag("vids"), tag("MJPG");
  for (std::uint32_t v :
       {0u, 0u, 0u, 1u, static_cast<std::uint32_t>(fps), 0u, 0u, w * h * 3, 0xFFFFFFFFu, 0u})
    put32(v);
  put32(0), put32(w | (h << 16));  // rcFrame: 0, 0, w, h as 16-bit values
  tag("strf"), put32(40);
  put32(40), put32(w), put32(h), put32(1u | (24u << 16)), tag("MJPG"), put32(w * h * 3);
  for (int i = 0; i < 4; ++i) put32(0);
  tag("LIST"), put32(0), tag("movi");
  if (!out_ || out_.tellp() != static_cast<std::streamoff>(kHeaderBytes))
    detail::fail(path.string(), ": cannot write a video here");
}

MjpegAviWriter::~MjpegAviWriter() {
  if (closed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void MjpegAviWriter::write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.size() != size_)
    detail::fail(path_.string(), ": a video frame of another size or type");
  std::vector<std::uint8_t> jpeg;
  if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90}))
    detail::fail(path_.string(), ": JPEG encoding failed");
  offsets_.push_back(static_cast<std::uint32_t>(out_.tellp() - kMoviTag));
  sizes_.push_back(static_cast<std::uint32_t>(jpeg.size()));
  out_.write("00dc", 4);
  put32(static_cast<std::uint32_t>(jpeg.size()));
  out_.write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
  if (jpeg.size() % 2) out_.put('\0');  // chunks are padded to even sizes
  if (!out_) detail::fail(path_.string(), ": cannot write a video frame (disk full?)");
}

void MjpegAviWriter::close() {
  const std::streamoff index = out_.tellp();
  out_.write("idx1", 4);
  put32(static_cast<std::uint32_t>(16 * offsets_.size()));
  for (std::size_t i = 0; i < offsets_.size(); ++i) {
    out_.write("00dc", 4);
    put32(0x10);  // a key frame
    put32(offsets_[i]);
    put32(sizes_[i]);
  }
  const std::streamoff end = out_.tellp();
  patch32(kRiffSize, static_cast<std::uint32_t>(end - 8));
  patch32(kAvihTotalFrames, static_cast<std::uint32_t>(offsets_.size()));
  patch32(kStrhLength, static_cast<std::uint32_t>(offsets_.size()));
  patch32(kMoviSize, static_cast<std::uint32_t>(index - kMoviTag));
  out_.close();
  if (!out_) detail::fail(path_.string(), ": cannot finish the video");
  std::error_code ec;
  std::filesystem::rename(temporary_, path_, ec);
  if (ec) detail::fail(path_.string(), ": cannot rename the finished video: ", ec.message());
  closed_ = true;
}

void MjpegAviWriter::put32(std::uint32_t v) {
  const char bytes[4] = {static_cast<char>(v & 0xFF), static_cast<char>((v >> 8) & 0xFF),
                         static_cast<char>((v >> 16) & 0xFF), static_cast<char>(v >> 24)};
  out_.write(bytes, 4);
}

void MjpegAviWriter::patch32(std::streamoff at, std::uint32_t v) {
  out_.seekp(at);
  put32(v);
}

}  // namespace handseg::cli
