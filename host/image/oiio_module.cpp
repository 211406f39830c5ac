// libclshade_oiio.so: OpenImageIO behind image/oiio_module.h. Each function
// is the OpenImageIO call the image stage made before it was moved here.
#include "image/oiio_module.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

namespace clshade::oiio_module {
namespace {

class OiioInput final : public FileInput {
 public:
  explicit OiioInput(std::unique_ptr<OIIO::ImageInput> in) : in_(std::move(in)) {
    const OIIO::ImageSpec& spec = in_->spec();
    header_.width = spec.width;
    header_.height = spec.height;
    header_.depth = spec.depth;
    header_.channels = spec.nchannels;
    header_.format = in_->format_name();
    const OIIO::TypeDesc type = spec.format;
    header_.is_float = type.is_floating_point();
    header_.bits = spec.get_int_attribute("oiio:BitsPerSample", int(type.size() * 8));
    if (type.basetype == OIIO::TypeDesc::UINT8) header_.integer_max = 255;
    if (type.basetype == OIIO::TypeDesc::UINT16) header_.integer_max = 65535;
  }
  const FileHeader& header() const override { return header_; }
  bool read_float(int channels, float* out, std::string* error) override {
    const bool ok = in_->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, out);
    if (!ok) *error = in_->geterror();
    in_->close();
    return ok;
  }

 private:
  std::unique_ptr<OIIO::ImageInput> in_;
  FileHeader header_;
};

std::unique_ptr<FileInput> open(const std::string& path, bool unassociated_alpha, std::string* error) {
  OIIO::ImageSpec config;
  if (unassociated_alpha) config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    *error = OIIO::geterror();
    return nullptr;
  }
  return std::make_unique<OiioInput>(std::move(in));
}

bool write(const std::string& path, const char* format, int width, int height, bool is_float, const void* pixels,
           const std::string& datetime, std::string* error) {
  const OIIO::TypeDesc type = is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  auto out = OIIO::ImageOutput::create(format);
  if (!out) {
    *error = OIIO::geterror();
    return false;
  }
  OIIO::ImageSpec spec(width, height, 3, type);
  spec.attribute("DateTime", datetime);
  if (!out->open(path, spec)) {
    *error = out->geterror();
    return false;
  }
  if (!out->write_image(type, pixels)) {
    *error = out->geterror();
    out->close();
    return false;
  }
  if (!out->close()) {
    *error = out->geterror();
    return false;
  }
  return true;
}

int text_width(const std::string& text, int size, const std::string& font, std::string* error) {
  const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, size, font);
  if (!r.defined()) {
    *error = OIIO::geterror();
    return -1;
  }
  return r.width();
}

class OiioCanvas final : public Canvas {
 public:
  OiioCanvas(int width, int height, const float background[3])
      : buf_(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT)) {
    const float bg[3] = {background[0], background[1], background[2]};
    OIIO::ImageBufAlgo::fill(buf_, bg);
  }
  bool paste(int x, int y, int width, int height, const float* rgb, std::string* error) override {
    const OIIO::ImageBuf tile(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT), const_cast<float*>(rgb));
    if (OIIO::ImageBufAlgo::paste(buf_, x, y, 0, 0, tile)) return true;
    *error = buf_.geterror();
    return false;
  }
  bool draw_text(int x, int y, const std::string& text, int size, const std::string& font, const float colour[3],
                 std::string* error) override {
    const float c[3] = {colour[0], colour[1], colour[2]};
    if (OIIO::ImageBufAlgo::render_text(buf_, x, y, text, size, font, c,
                                        OIIO::ImageBufAlgo::TextAlignX::Center, OIIO::ImageBufAlgo::TextAlignY::Top))
      return true;
    *error = buf_.geterror();
    return false;
  }
  bool get_rgb8(std::vector<unsigned char>* out, std::string* error) override {
    out->resize(size_t(buf_.spec().width) * buf_.spec().height * 3);
    if (buf_.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, out->data())) return true;
    *error = buf_.geterror();
    return false;
  }

 private:
  OIIO::ImageBuf buf_;
};

std::unique_ptr<Canvas> canvas(int width, int height, const float background[3]) {
  return std::make_unique<OiioCanvas>(width, height, background);
}

const Functions kFunctions{kVersion, open, write, text_width, canvas};

}  // namespace
}  // namespace clshade::oiio_module

extern "C" __attribute__((visibility("default"))) const clshade::oiio_module::Functions* clshade_oiio_module_v1() {
  return &clshade::oiio_module::kFunctions;
}
