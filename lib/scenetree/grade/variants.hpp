// Variants of an exercise: a different scene for each student, with the
// original's character and difficulty (docs/grading.md, "Variants").
//
//   const auto variants = grade::make_variants(io::read_exercise("KD1.json"), 30, 2024);
//   // variants[0].exercise.id == "KD1-v01"; variants[0].graded has its reference
//
// The same original, count and seed give the same variants on every
// platform: the random numbers are std::mt19937's raw output, never the
// standard library's distributions (which differ between implementations).
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <scenetree/grade/grade.hpp>
#include <scenetree/io/exercise_io.hpp>

namespace scenetree::grade {

/// What a variant keeps of one graded part.
struct PartCharacter {
  std::string kind;
  // Traversals.
  std::set<KdCase> cases;  ///< the cases 6.1, 6.2, 6.3 the reference needs
  bool hit = false;        ///< the reference ray hits a body
  int steps = 0;           ///< the reference trace's steps (a point query: the nodes entered)
  bool prunes = false;     ///< a BVH traversal drops a box beyond the nearest hit
  // Builds.
  int leaves = 0;
  int depth = 0;
};

/// Every part's character, from the references prepare() computed.
std::vector<PartCharacter> character_of(const GradingExercise& exercise);

/// How far a variant may move from the original, both ways, as a fraction
/// of the original's value (traversal steps, build leaves), and the build
/// depth in levels.
inline constexpr double kStepBand = 0.4;
inline constexpr double kLeafBand = 0.4;
inline constexpr int kDepthBand = 1;

/// Whether a variant's parts keep the original's: the cases contained, a
/// hit where the original hits, steps and leaves within their bands, the
/// depth within kDepthBand.
bool keeps_character(const std::vector<PartCharacter>& original,
                     const std::vector<PartCharacter>& variant);

struct Variant {
  io::Exercise exercise;   ///< self-contained: scene embedded, no file
  GradingExercise graded;  ///< prepare(exercise)
  int attempts = 0;        ///< scenes drawn until this one was accepted
};

/// Scenes drawn per variant before giving up (InputError then).
inline constexpr int kMaxVariantAttempts = 4000;

/// `count` variants (1..99) of `original`, ids "<id>-v01", ...; variant i
/// depends on the seed and i only, not on the count. Throws InputError when
/// the grader cannot prepare the original's kind, or when no scene keeps the
/// character within kMaxVariantAttempts.
std::vector<Variant> make_variants(const io::Exercise& original, int count, std::uint32_t seed);

/// "KD1-v01": the id of variant `index` (1-based).
std::string variant_id(const std::string& original_id, int index);

}  // namespace scenetree::grade
