// pack_peers.hpp — what other engines store per vertex for a tangent frame,
// re-implemented for the comparison of `onb pack-accuracy --peers` only (not
// API): each peer's encode and decode, and its errors over the same frames as
// ours.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "onb/tangent.hpp"

namespace onb::study {

struct PeerStats {
    std::string name;
    int bits = 0;       // per vertex
    std::string source; // whose scheme, and what we assumed
    std::size_t frames = 0;
    double normal_rms = 0, normal_max = 0;     // degrees
    double rotation_rms = 0, rotation_max = 0; // degrees, the whole frame
    std::size_t handedness_errors = 0;
};

// Every peer and onb's two layouts (continuous reference) over `frames`.
std::vector<PeerStats> measure_peers(const std::vector<TangentFrame>& frames);

} // namespace onb::study
