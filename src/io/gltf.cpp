#include "io/gltf.hpp"

#include <cstring>
#include <map>

#include <tiny_gltf.h>

#include "io/input_error.hpp"

namespace onb::io {

struct GltfAsset::Model {
    tinygltf::Model m;
};

namespace {

// Images are neither decoded nor re-encoded: onb touches only meshes, so an
// image keeps its URI or buffer view as it was.
bool leave_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*)
{
    return true;
}
bool keep_image_uri(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*)
{
    return false; // not written: the image's own URI is kept
}

std::string primitive_name(const tinygltf::Model& m, std::size_t mesh, std::size_t primitive)
{
    const std::string& name = m.meshes[mesh].name;
    return "mesh " + std::to_string(mesh) + (name.empty() ? "" : " '" + name + "'") + " primitive " +
           std::to_string(primitive);
}

// The bytes of accessor `index` with `components` 4-byte components of
// `component_type` per element, unpacked from its buffer view's stride.
std::vector<std::uint32_t> read_accessor(const tinygltf::Model& m, int index, int component_type, int components,
                                         const std::string& where)
{
    if (index < 0 || std::size_t(index) >= m.accessors.size())
        throw InputError(where + ": accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
    const bool float_type = component_type == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (a.componentType != component_type || tinygltf::GetNumComponentsInType(std::uint32_t(a.type)) != components ||
        a.normalized)
        throw InputError(where + ": not " + (float_type ? "float" : "unsigned int") + " with " +
                         std::to_string(components) + " components (componentType " + std::to_string(a.componentType) +
                         ", type " + std::to_string(a.type) + ")");
    if (a.sparse.isSparse || a.bufferView < 0 || std::size_t(a.bufferView) >= m.bufferViews.size())
        throw InputError(where + ": sparse, compressed or without a buffer view (onb reads plain buffer views)");
    const tinygltf::BufferView& view = m.bufferViews[std::size_t(a.bufferView)];
    const std::size_t element = std::size_t(components) * 4, stride = std::size_t(a.ByteStride(view));
    const std::size_t start = view.byteOffset + a.byteOffset;
    const bool fits = view.buffer >= 0 && std::size_t(view.buffer) < m.buffers.size() && a.count > 0 &&
                      stride >= element && a.byteOffset + (a.count - 1) * stride + element <= view.byteLength &&
                      view.byteOffset + view.byteLength <= m.buffers[std::size_t(view.buffer)].data.size();
    if (!fits) throw InputError(where + ": its elements do not lie inside its buffer view and buffer");
    const unsigned char* bytes = m.buffers[std::size_t(view.buffer)].data.data() + start;
    std::vector<std::uint32_t> out(a.count * std::size_t(components));
    for (std::size_t i = 0; i < a.count; ++i)
        std::memcpy(&out[i * std::size_t(components)], bytes + i * stride, element);
    return out;
}

// A distinct (NORMAL, TANGENT) accessor pair, or _TANGENT_FRAME accessor,
// and the primitives that use it.
struct Group {
    int first = -1, second = -1;
    std::string where;
    std::vector<std::pair<std::size_t, std::size_t>> primitives;
};

int attribute(const tinygltf::Primitive& p, const char* name)
{
    const auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

std::vector<Group> frame_groups(const tinygltf::Model& m, const std::string& path)
{
    std::vector<Group> groups;
    std::map<std::pair<int, int>, std::size_t> seen;
    for (std::size_t i = 0; i < m.meshes.size(); ++i)
        for (std::size_t j = 0; j < m.meshes[i].primitives.size(); ++j) {
            const tinygltf::Primitive& p = m.meshes[i].primitives[j];
            const std::string where = path + ": " + primitive_name(m, i, j);
            const int normal = attribute(p, "NORMAL"), tangent = attribute(p, "TANGENT");
            if (normal < 0) throw InputError(where + " has no NORMAL: there is no frame to pack");
            if (tangent < 0)
                throw InputError(where + " has NORMAL but no TANGENT: onb pack invents no tangents "
                                         "(generate them in the asset pipeline, e.g. with MikkTSpace)");
            const auto [it, fresh] = seen.try_emplace({normal, tangent}, groups.size());
            if (fresh) groups.push_back({normal, tangent, where, {}});
            groups[it->second].primitives.emplace_back(i, j);
        }
    if (groups.empty()) throw InputError(path + ": no mesh primitives");
    return groups;
}

std::string load_error(const std::string& path, const std::string& err)
{
    std::string line = err.substr(0, err.find('\n'));
    return path + ": not a glTF asset onb can read (" + (line.empty() ? "tinygltf gave no reason" : line) + ")";
}

} // namespace

bool is_gltf(const std::string& path)
{
    return path.ends_with(".gltf") || path.ends_with(".glb");
}

GltfAsset::GltfAsset(const std::string& path) : path_(path), model_(std::make_unique<Model>())
{
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(leave_image, nullptr);
    std::string err, warn;
    const bool ok = path.ends_with(".glb") ? loader.LoadBinaryFromFile(&model_->m, &err, &warn, path)
                                           : loader.LoadASCIIFromFile(&model_->m, &err, &warn, path);
    if (!ok) throw InputError(load_error(path, err));
    for (std::size_t i = 0; i < model_->m.images.size(); ++i) {
        const tinygltf::Image& image = model_->m.images[i];
        if (image.uri.empty() && image.bufferView < 0)
            throw InputError(path + ": image " + std::to_string(i) +
                             " is a data URI, which onb pack would not carry over (move it to a file or buffer view)");
    }
}

GltfAsset::~GltfAsset() = default;

std::vector<TangentFrame> GltfAsset::frames() const
{
    std::vector<TangentFrame> out;
    for (const Group& g : frame_groups(model_->m, path_)) {
        const auto normal = read_accessor(model_->m, g.first, TINYGLTF_COMPONENT_TYPE_FLOAT, 3, g.where + " NORMAL");
        const auto tangent = read_accessor(model_->m, g.second, TINYGLTF_COMPONENT_TYPE_FLOAT, 4, g.where + " TANGENT");
        if (normal.size() / 3 != tangent.size() / 4)
            throw InputError(g.where + ": NORMAL has " + std::to_string(normal.size() / 3) + " elements, TANGENT " +
                             std::to_string(tangent.size() / 4));
        for (std::size_t v = 0; v < normal.size() / 3; ++v) {
            TangentFrame f;
            std::memcpy(&f.n.x, &normal[3 * v], 12);
            std::memcpy(&f.t.x, &tangent[4 * v], 12);
            std::memcpy(&f.w, &tangent[4 * v + 3], 4);
            out.push_back(f);
        }
    }
    return out;
}

std::string GltfAsset::frame_name(std::size_t frame) const
{
    for (const Group& g : frame_groups(model_->m, path_)) {
        const std::size_t count = model_->m.accessors[std::size_t(g.first)].count;
        if (frame < count) return g.where.substr(path_.size() + 2) + " vertex " + std::to_string(frame);
        frame -= count;
    }
    return "a frame past the end";
}

std::vector<std::string> GltfAsset::morphed() const
{
    std::vector<std::string> out;
    const tinygltf::Model& m = model_->m;
    for (std::size_t i = 0; i < m.meshes.size(); ++i)
        for (std::size_t j = 0; j < m.meshes[i].primitives.size(); ++j)
            for (const auto& target : m.meshes[i].primitives[j].targets)
                if (target.count("NORMAL") || target.count("TANGENT")) {
                    out.push_back(path_ + ": " + primitive_name(m, i, j) +
                                  " has morph targets that move NORMAL or TANGENT");
                    break;
                }
    return out;
}

namespace {

const char* const record_key = "onb";

// Appends `words` to buffer 0 as a new buffer view and accessor; its index.
int add_word_accessor(tinygltf::Model& m, const std::vector<std::uint64_t>& words, const TangentRecord& record)
{
    if (m.buffers.empty()) m.buffers.emplace_back();
    std::vector<unsigned char>& data = m.buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4); // accessors of 4-byte components start at a multiple of 4
    const std::size_t halves = std::size_t(record.layout / 32), offset = data.size();
    data.resize(offset + words.size() * halves * 4);
    for (std::size_t i = 0; i < words.size(); ++i)
        for (std::size_t h = 0; h < halves; ++h) {
            const auto half = std::uint32_t(words[i] >> (32 * h));
            std::memcpy(&data[offset + (i * halves + h) * 4], &half, 4);
        }
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = words.size() * halves * 4;
    view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    m.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = int(m.bufferViews.size() - 1);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = words.size();
    a.type = halves == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_SCALAR;
    a.extras = tinygltf::Value(tinygltf::Value::Object{{record_key, tinygltf::Value(record_text(record))}});
    m.accessors.push_back(a);
    return int(m.accessors.size() - 1);
}

// The record in a _TANGENT_FRAME accessor's extras.
TangentRecord accessor_record(const tinygltf::Accessor& a, const std::string& where)
{
    const tinygltf::Value& v = a.extras.IsObject() ? a.extras.Get(record_key) : tinygltf::Value();
    const auto record = v.IsString() ? parse_record(v.Get<std::string>(), where) : std::nullopt;
    if (!record)
        throw InputError(where +
                         ": its accessor's extras hold no \"onb\" record (onb-tangent-1 layout=... reference=...)");
    return *record;
}

} // namespace

void GltfAsset::set_words(const std::vector<std::uint64_t>& words, const TangentRecord& record, bool drop_float)
{
    tinygltf::Model& m = model_->m;
    std::size_t done = 0;
    for (const Group& g : frame_groups(m, path_)) {
        const std::size_t count = m.accessors[std::size_t(g.first)].count;
        if (done + count > words.size()) throw std::logic_error("set_words: fewer words than frames");
        const std::vector<std::uint64_t> part(words.begin() + long(done), words.begin() + long(done + count));
        done += count;
        const int accessor = add_word_accessor(m, part, record);
        for (const auto& [i, j] : g.primitives) {
            auto& attributes = m.meshes[i].primitives[j].attributes;
            attributes[tangent_frame_attribute] = accessor;
            if (drop_float) attributes.erase("NORMAL"), attributes.erase("TANGENT");
        }
    }
    if (done != words.size()) throw std::logic_error("set_words: more words than frames");
}

std::vector<std::uint64_t> GltfAsset::words(TangentRecord& record) const
{
    const tinygltf::Model& m = model_->m;
    std::vector<std::uint64_t> out;
    std::map<int, bool> seen;
    std::string first_where;
    for (std::size_t i = 0; i < m.meshes.size(); ++i)
        for (std::size_t j = 0; j < m.meshes[i].primitives.size(); ++j) {
            const std::string where = path_ + ": " + primitive_name(m, i, j);
            const int index = attribute(m.meshes[i].primitives[j], tangent_frame_attribute);
            if (index < 0) throw InputError(where + " has no " + tangent_frame_attribute + " (pack it with onb pack)");
            if (seen[index]) continue;
            seen[index] = true;
            if (std::size_t(index) >= m.accessors.size())
                throw InputError(where + ": accessor " + std::to_string(index) + " does not exist");
            const TangentRecord r =
                accessor_record(m.accessors[std::size_t(index)], where + " " + tangent_frame_attribute);
            if (first_where.empty())
                record = r, first_where = where;
            else if (r.layout != record.layout || r.reference != record.reference)
                throw InputError(where + ": its record (" + record_text(r) + ") differs from that of " + first_where);
            const auto halves = read_accessor(m, index, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, r.layout / 32,
                                              where + " " + tangent_frame_attribute);
            for (std::size_t k = 0; k < halves.size(); k += std::size_t(r.layout / 32))
                out.push_back(r.layout == 64 ? halves[k] | std::uint64_t(halves[k + 1]) << 32 : halves[k]);
        }
    if (out.empty()) throw InputError(path_ + ": no mesh primitives");
    return out;
}

void GltfAsset::write(std::ostream& out, bool binary) const
{
    tinygltf::Model copy = model_->m;
    for (tinygltf::Buffer& b : copy.buffers) b.uri.clear(); // embedded: one file holds the asset
    tinygltf::TinyGLTF writer;
    writer.SetImageWriter(keep_image_uri, nullptr);
    if (!writer.WriteGltfSceneToStream(&copy, out, !binary, binary))
        throw std::runtime_error("tinygltf could not write the asset");
}

} // namespace onb::io
