// render_packed.cpp — `onb render --frames packed`: the sphere's frames
// packed per grid point on the host, and the vertex stage's decoding checked
// against the C++ decoder (render.hpp).
#include <cmath>
#include <cstring>

#include "onb/tangent.hpp"
#include "study/render.hpp"

namespace onb::study {

std::vector<std::uint32_t> pack_sphere_frames(Method reference)
{
    const double pi = 3.14159265358979323846;
    std::vector<std::uint32_t> words;
    words.reserve(std::size_t(sphere_rings + 1) * sphere_segments);
    for (std::uint32_t i = 0; i <= sphere_rings; ++i) {
        // As onb_render.vert: the middle ring exactly z = 0, the poles exact.
        const double lat = pi * (double(int(sphere_rings / 2) - int(i)) / sphere_rings);
        const double rho = (i == 0 || i == sphere_rings) ? 0.0 : std::cos(lat);
        const double z = i == 0 ? 1.0 : (i == sphere_rings ? -1.0 : std::sin(lat));
        for (std::uint32_t j = 0; j < sphere_segments; ++j) {
            const double lon = 2 * pi * (double(j) / sphere_segments);
            const glm::vec3 n(float(rho * std::cos(lon)), float(rho * std::sin(lon)), float(z));
            const glm::vec3 t(float(-std::sin(lon)), float(std::cos(lon)), 0.0f); // d/dphi, unit
            words.push_back(std::uint32_t(pack_tangent_frame(reference, tangent_bits32, n, t, 1.0f)));
        }
    }
    return words;
}

VertexCheck check_decoded(Method reference, const std::vector<std::uint32_t>& words, const std::vector<float>& decoded,
                          bool exact_required)
{
    VertexCheck c;
    c.points = words.size();
    c.exact_required = exact_required;
    for (std::size_t g = 0; g < words.size(); ++g) {
        const TangentFrame f = unpack_tangent_frame(reference, tangent_bits32, words[g]);
        const float ref[7] = {f.n.x, f.n.y, f.n.z, f.t.x, f.t.y, f.t.z, f.w};
        const float* dev = &decoded[7 * g];
        std::uint32_t first;
        std::memcpy(&first, dev, 4);
        if (first == 0x7fa5a5a5u) { // the poison: no vertex stored this point
            ++c.unwritten;
            continue;
        }
        for (int k = 0; k < 7; ++k) {
            if (std::memcmp(&dev[k], &ref[k], 4) != 0) ++c.differing;
            const double d = std::abs(double(dev[k]) - double(ref[k]));
            c.max_abs = std::isnan(d) ? INFINITY : std::max(c.max_abs, d);
        }
    }
    // Elsewhere: within 16 float ULPs of 1 per unit component (as
    // study/tolerance.hpp's factor for one division and one sqrt).
    c.pass = c.unwritten == 0 && (exact_required ? c.differing == 0 : c.max_abs <= 16 * 0x1p-24);
    return c;
}

} // namespace onb::study
