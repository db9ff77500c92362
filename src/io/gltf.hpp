// gltf.hpp — glTF 2.0 assets (.gltf, .glb) for `onb pack` and `onb unpack`,
// read and written by tinygltf (Debian's libtinygltf-dev), not by a parser of
// ours: the NORMAL and TANGENT of every primitive in, the packed words out as
// a _TANGENT_FRAME attribute (UNSIGNED_INT, SCALAR; VEC2 low, high for the
// 64-bit layout) whose accessor's extras carry the record
// ({"onb": "onb-tangent-1 layout=32 reference=continuous"}).
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "io/words.hpp"
#include "onb/tangent.hpp"

namespace onb::io {

// By extension: .gltf or .glb.
bool is_gltf(const std::string& path);

// The attribute the words go in (an application-specific name, as the
// glTF specification asks: a leading underscore).
inline constexpr const char* tangent_frame_attribute = "_TANGENT_FRAME";

class GltfAsset {
public:
    // Loads the whole asset; throws InputError naming the file for anything
    // tinygltf refuses, and for data-URI images, which would be lost on write.
    explicit GltfAsset(const std::string& path);
    ~GltfAsset();
    GltfAsset(const GltfAsset&) = delete;
    GltfAsset& operator=(const GltfAsset&) = delete;

    // The frames of every distinct (NORMAL, TANGENT) accessor pair, in order
    // of first use. Throws InputError naming the mesh and primitive where a
    // primitive has no TANGENT (onb invents none) or stores NORMAL or TANGENT
    // in a form other than float VEC3 / VEC4 in a buffer view.
    std::vector<TangentFrame> frames() const;
    // "mesh 0 'name' primitive 1 vertex 3" for frame `frame` of frames().
    std::string frame_name(std::size_t frame) const;
    // One line per primitive whose morph targets move NORMAL or TANGENT,
    // which the packed words, of the base mesh, cannot follow.
    std::vector<std::string> morphed() const;

    // The words of frames(), in its order, as each primitive's
    // _TANGENT_FRAME; with `drop_float` its NORMAL and TANGENT are removed
    // (the caller refuses that where morphed() names a primitive).
    void set_words(const std::vector<std::uint64_t>& words, const TangentRecord& record, bool drop_float);

    // The words of every distinct _TANGENT_FRAME accessor, in order of first
    // use, and their record. Throws InputError where a primitive has none or
    // the records disagree.
    std::vector<std::uint64_t> words(TangentRecord& record) const;

    // Every buffer embedded: in the .glb's binary chunk (the first) or as
    // data URIs, so that one file holds the asset. Images keep their URIs.
    void write(std::ostream& out, bool binary) const;

private:
    struct Model;
    std::string path_;
    std::unique_ptr<Model> model_;
};

} // namespace onb::io
