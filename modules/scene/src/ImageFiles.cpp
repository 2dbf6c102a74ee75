#include "penumbra/scene/ImageFiles.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

// The image is encoded in memory and written with AtomicFileWriter, whose every write is checked:
// a full disk or a kill leaves the old image as it was. (OpenImageIO's own file writers do not
// always report a failed write: a PNG cut short by a file-size limit came back as success.)
void writeImage(const std::filesystem::path& path, int width, int height, OIIO::TypeDesc type,
                const void* data) {
    const std::string name = path.string();
    auto out = OIIO::ImageOutput::create(name);  // the format follows the target's extension
    if (!out) throw Error(name, "cannot write this image format: " + OIIO::geterror());
    if (!out->supports("ioproxy"))
        throw Error(name, std::string("cannot write ") + out->format_name() +
                              " images safely; use .png, .tif or .exr");
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    OIIO::Filesystem::IOProxy* proxy = &memory;
    OIIO::ImageSpec spec(width, height, 4, type);
    spec.attribute("Software", "Penumbra");
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    if (!out->open(name, spec)) throw Error(name, "cannot encode image: " + out->geterror());
    const bool ok = out->write_image(type, data);
    const bool closed = out->close();
    if (!ok || !closed) throw Error(name, "cannot encode image: " + out->geterror());
    AtomicFileWriter file(path);
    file.reserve(encoded.size());
    file.write(encoded.data(), encoded.size());
    file.commit();
}

}  // namespace

void writeImageRgba8(const std::filesystem::path& path, int width, int height,
                     const std::vector<uint8_t>& rgba) {
    if (rgba.size() != static_cast<std::size_t>(width) * height * 4)
        throw Error(path.string(), "image size mismatch");
    writeImage(path, width, height, OIIO::TypeDesc::UINT8, rgba.data());
}

void writeImageFloat(const std::filesystem::path& path, int width, int height,
                     const std::vector<glm::vec4>& rgba) {
    if (rgba.size() != static_cast<std::size_t>(width) * height)
        throw Error(path.string(), "image size mismatch");
    writeImage(path, width, height, OIIO::TypeDesc::FLOAT, rgba.data());
}

std::vector<uint8_t> readImageRgba8(const std::filesystem::path& path, int& width, int& height) {
    const std::string name = path.string();
    auto in = OIIO::ImageInput::open(name);
    if (!in) throw Error(name, "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    width = spec.width;
    height = spec.height;
    std::vector<uint8_t> rgba(static_cast<std::size_t>(width) * height * 4, 255);
    const int channels = std::min(spec.nchannels, 4);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, rgba.data(), 4))
        throw Error(name, "cannot read image: " + in->geterror());
    in->close();
    return rgba;
}

}  // namespace penumbra
