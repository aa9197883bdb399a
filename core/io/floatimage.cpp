#include "core/io/floatimage.h"

#include "core/io/sceneio.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>

namespace core {

namespace {

/// OpenEXR writes into this string, which writeFileAtomically then puts in place.
class StringOStream final : public Imf::OStream
{
public:
    StringOStream() : Imf::OStream("memory") { }
    void write(const char c[], int n) override
    {
        if (m_at + size_t(n) > m_bytes.size())
            m_bytes.resize(m_at + size_t(n));
        std::memcpy(m_bytes.data() + m_at, c, size_t(n));
        m_at += size_t(n);
    }
    uint64_t tellp() override { return m_at; }
    void seekp(uint64_t pos) override { m_at = size_t(pos); }
    std::string m_bytes;

private:
    size_t m_at = 0;
};

const char *const kSamples = "phong.samples";
const char *const kFirst = "phong.firstSample";
const char *const kStrata = "phong.strata";
const char *const kScene = "phong.scene";
const char *const kEncoding = "phong.encoding";

Result<void> writeExr(const FloatImage &image, const std::string &path, const FloatImageInfo &info)
{
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        const char *names[4] = {"R", "G", "B", "A"};
        Imf::FrameBuffer fb;
        const size_t xStride = sizeof(float) * size_t(image.channels);
        for (int c = 0; c < image.channels; ++c) {
            header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, const_cast<char *>(reinterpret_cast<const char *>(
                                                              image.data.data() + c)),
                                           xStride, xStride * size_t(image.width)));
        }
        header.insert(kSamples, Imf::IntAttribute(info.samples));
        header.insert(kFirst, Imf::IntAttribute(info.firstSample));
        header.insert(kStrata, Imf::IntAttribute(info.strata));
        header.insert(kScene, Imf::StringAttribute(info.scene));
        header.insert(kEncoding, Imf::StringAttribute(info.encoding == Encoding::Srgb ? "srgb" : "direct"));
        StringOStream out;
        {
            Imf::OutputFile file(out, header);
            file.setFrameBuffer(fb);
            file.writePixels(image.height);
        }
        return writeFileAtomically(path, out.m_bytes);
    } catch (const std::exception &e) {
        return Error {path, "", std::string("cannot write OpenEXR: ") + e.what()};
    }
}

Result<void> writePfm(const FloatImage &image, const std::string &path)
{
    // "PF", width height, scale (negative: little-endian), then rows bottom to top.
    char head[64];
    const int n = std::snprintf(head, sizeof head, "PF\n%d %d\n-1.0\n", image.width, image.height);
    std::string bytes(head, size_t(n));
    bytes.reserve(bytes.size() + size_t(image.width) * size_t(image.height) * 12);
    for (int j = image.height - 1; j >= 0; --j)
        for (int i = 0; i < image.width; ++i) {
            const float *px = image.data.data() + (size_t(j) * size_t(image.width) + size_t(i)) * size_t(image.channels);
            static_assert(sizeof(float) == 4);
            bytes.append(reinterpret_cast<const char *>(px), 12);  // x86-64: little-endian
        }
    return writeFileAtomically(path, bytes);
}

}  // namespace

std::string lowerExtension(const std::string &path)
{
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

bool isFloatImagePath(const std::string &path)
{
    const std::string ext = lowerExtension(path);
    return ext == "exr" || ext == "pfm";
}

Result<void> writeFloatImageFile(const FloatImage &image, const std::string &path, const FloatImageInfo &info)
{
    if (image.width <= 0 || image.height <= 0 || (image.channels != 3 && image.channels != 4) ||
        image.data.size() != size_t(image.width) * size_t(image.height) * size_t(image.channels))
        return Error {path, "", "empty image"};
    const std::string ext = lowerExtension(path);
    if (ext == "exr")
        return writeExr(image, path, info);
    if (ext == "pfm")
        return writePfm(image, path);
    return Error {path, "", "unsupported float image format (use .exr or .pfm)"};
}

Result<FloatImage> readExrFile(const std::string &path, FloatImageInfo &info)
{
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header &h = file.header();
        const Imath::Box2i dw = h.dataWindow();
        FloatImage image;
        image.width = dw.max.x - dw.min.x + 1;
        image.height = dw.max.y - dw.min.y + 1;
        if (image.width <= 0 || image.height <= 0 || double(image.width) * image.height > double(1 << 28))
            return Error {path, "", "image size out of range"};
        for (const char *c : {"R", "G", "B"})
            if (!h.channels().findChannel(c))
                return Error {path, "", std::string("no ") + c + " channel"};
        image.channels = h.channels().findChannel("A") ? 4 : 3;
        image.data.assign(size_t(image.width) * size_t(image.height) * size_t(image.channels), 0.0f);
        const char *names[4] = {"R", "G", "B", "A"};
        const size_t xStride = sizeof(float) * size_t(image.channels);
        Imf::FrameBuffer fb;
        char *base = reinterpret_cast<char *>(image.data.data()) -
                     (ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * image.width) * ptrdiff_t(xStride);
        for (int c = 0; c < image.channels; ++c)
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + sizeof(float) * size_t(c), xStride,
                                           xStride * size_t(image.width)));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        info = FloatImageInfo {};
        if (const auto *a = h.findTypedAttribute<Imf::IntAttribute>(kSamples))
            info.samples = a->value();
        if (const auto *a = h.findTypedAttribute<Imf::IntAttribute>(kFirst))
            info.firstSample = a->value();
        if (const auto *a = h.findTypedAttribute<Imf::IntAttribute>(kStrata))
            info.strata = a->value();
        if (const auto *a = h.findTypedAttribute<Imf::StringAttribute>(kScene))
            info.scene = a->value();
        if (const auto *a = h.findTypedAttribute<Imf::StringAttribute>(kEncoding))
            info.encoding = a->value() == "srgb" ? Encoding::Srgb : Encoding::Direct;
        return image;
    } catch (const std::exception &e) {
        return Error {path, "", std::string("cannot read OpenEXR: ") + e.what()};
    }
}

Result<FloatImage> readPfmFile(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error {path, "", "cannot open"};
    std::string magic;
    int w = 0, h = 0;
    double scale = 0.0;
    in >> magic >> w >> h >> scale;
    in.get();
    if ((magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || scale == 0.0 || double(w) * h > double(1 << 28))
        return Error {path, "", "not a portable float map"};
    const int inChannels = magic == "PF" ? 3 : 1;
    std::vector<float> raw(size_t(w) * size_t(h) * size_t(inChannels));
    if (!in.read(reinterpret_cast<char *>(raw.data()), std::streamsize(raw.size() * sizeof(float))))
        return Error {path, "", "truncated pixel data"};
    if (scale > 0.0)  // big-endian
        for (float &f : raw) {
            std::uint32_t u;
            std::memcpy(&u, &f, 4);
            u = __builtin_bswap32(u);
            std::memcpy(&f, &u, 4);
        }
    FloatImage image {w, h, 3, std::vector<float>(size_t(w) * size_t(h) * 3)};
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 3; ++c)
                image.data[(size_t(j) * size_t(w) + size_t(i)) * 3 + size_t(c)] =
                    raw[(size_t(h - 1 - j) * size_t(w) + size_t(i)) * size_t(inChannels) + size_t(inChannels == 3 ? c : 0)];
    return image;
}

std::string sceneFingerprint(const Scene &scene, int width, int height)
{
    std::uint64_t hash = 0xcbf29ce484222325ull;
    const std::string text = writeScene(scene) + std::to_string(width) + "x" + std::to_string(height);
    for (unsigned char c : text) {
        hash ^= c;
        hash *= 0x100000001b3ull;
    }
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(hash));
    return out;
}

}  // namespace core
