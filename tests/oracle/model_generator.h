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
//
// Profiles: "default" is the generator as it always was (a seed gives the same file as before profiles
// existed, so earlier oracle results stay reproducible). "provable" is made for the runtime property
// (pgcd-run as a second oracle, issue 14), which only says something about models that pgcd-mc proves:
// two processes, lanes twice as far apart, every state ranged, every motion point annotated, every
// initial value given, no wrong annotation, no trap of the audit, abstract footprints that are large
// enough and none under an arm, every arm touching its mount, posts and annotations that follow from
// each other (GeneratorProfile's fields say each). The random perturbations (targets off the lane, pres that
// fail, obstacles anywhere) stay, so that some of its models are still refuted.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace pgcd::oracle {

struct GeneratorProfile {
  std::string name = "default";
  double three_processes = 0.5;  // chance of a third process
  double lane_spacing = 3.0;     // between the lanes of the movers (world y)
  double traps = 1.0;            // scales the chance of every trap of the audit (ring, creep, far, world
                                 // footprint of a carried arm, embedded child)
  double wrong_annotation = 0.03;  // chance that an annotation is off by 0.5 (at most one per model)
  double missing_initial_x = 0.08;  // chance that a mover's initial x is not given
  bool always_ranged = false;     // every state with a range
  bool always_annotated = false;  // no process without annotations
  bool large_abstract = false;    // no abstract footprint too small for the own one
  bool always_touching = false;   // every arm declared touching its mount
  bool ranges_around_lane = false;  // a mover's y range is around its lane, not around where its plan ends
  bool wide_intervals = false;    // interval annotations are +-0.1 (else +-0.01 or +-0.1, drawn per annotation:
                                  // a +-0.1 one before a +-0.01 one with no motion between cannot be proved)
  bool exact_posts = false;       // Go's post is x == tx (else sometimes |x - tx| <= 0.05)
  bool no_abstract_under_arm = false;  // a mover that carries an arm has no abstract footprint (the abstract
                                       // one reaches above the mount, into the arm's)
};

// The profile of that name ("default", "provable"); nullopt for an unknown name.
std::optional<GeneratorProfile> generator_profile(const std::string& name);

// The text of the random model of `seed`. `features` (optional) gets a short list of what it contains.
std::string generate_model(std::uint64_t seed, std::string* features = nullptr);
std::string generate_model(std::uint64_t seed, const GeneratorProfile& profile, std::string* features = nullptr);

}  // namespace pgcd::oracle
