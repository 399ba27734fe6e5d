// Random small .pgcdm models for the semantic oracle: 2-3 processes on the world, on world
// mounts or on another process's mount; states with and without ranges; box, sphere, cylinder, capsule,
// prism, hexprism and union footprints, sometimes an abstract footprint; 0-2 obstacles (on the world, a
// world mount or a process); handshake programs with sends, receives and 1-4 motions; followers that
// terminate early (parked) while their parent moves on; inputs with and without `connect`; annotations
// `x == c` and `a <= x && x <= b`; pres and posts with equalities and intervals; and a few deliberate
// traps of the audit (a footprint written in the world for a carried body, a ring around the own
// footprint, an embedded touching child, an eps-creep, far-away targets). Most plans are laid out in
// separate lanes so that many models are provable; random perturbations make some of them collide.
//
// Every model is self-contained text (inline programs), so a failing seed is a reproducible file.
#pragma once

#include <cstdint>
#include <string>

namespace pgcd::oracle {

// The text of the random model of `seed`. `features` (optional) gets a short list of what it contains.
std::string generate_model(std::uint64_t seed, std::string* features = nullptr);

}  // namespace pgcd::oracle
