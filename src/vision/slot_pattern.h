#pragma once
// The connector's slots in a circular profile sampled round its rim: the model's slot
// pattern (the slot angles of connector.json), turned, that best explains the profile
// as notches of one contrast polarity, darker or brighter than the rim. The model
// gives the geometry (how many slots, at which angles, how wide); which way the
// contrast goes is found, not assumed.
//
// Profile: n samples, sample k at angle 2 pi k / n (the caller's parametrisation
// round the rim, increasing with the model's slot angles); NaN = unknown (off the
// image). A notch response r_k = mean of the flanks (2 to 3 half widths off) minus the
// mean of the window (+- half_width): > 0 for a dark notch. For each polarity s (+1
// dark, -1 bright) and each turn k0, the pattern score is the sum over the slots of
// s r at k0 + a_j n / (2 pi); the best score wins. Each slot is then refined to the
// parabola peak of its response within +- half_width of the pattern, and the turn is
// the circular mean of (slot angle - model angle).
//
//   significance = mean slot response / its noise (the profile's sample-to-sample
//                  noise, as a box difference over the window and flank sizes)
//   ambiguity    = weakest slot response of the best other turn (farther than 4 half
//                  widths, modulo the pattern's symmetry, either polarity) / the weakest
//                  slot response of the best turn (at most 1; a turn that puts only some
//                  slots on notches is no rival)
// found when every slot with a known response has s r > 0, at most one slot is
// unknown, significance >= min_significance and ambiguity <= max_ambiguity.
//
// Cost: O(n * (slots + half_width)); ~0.1 ms for n = 720.

#include <string>
#include <vector>

namespace vdock {

struct SlotPatternOptions {
  double min_significance = 4.0;  // > 0: mean slot response in noise sigmas
  double max_ambiguity = 0.3;     // (0, 1]: second-best over best pattern score
  // Only turns within max_turn_from_hint_rad of hint_turn_rad are searched (the
  // learned detector's slot angles); a negative value searches every turn.
  double hint_turn_rad = 0.0;
  double max_turn_from_hint_rad = -1.0;

  std::string validate() const;  // empty when valid
};

struct SlotPattern {
  bool found = false;
  std::string reason;             // why not found ("" when found)
  int polarity = 0;               // +1 dark notches, -1 bright ones
  double turn_rad = 0;            // slot angles = model angles + turn (profile parametrisation)
  std::vector<double> angle_rad;  // per model slot, model order, refined, in [0, 2 pi)
  std::vector<bool> known;        // per model slot: its response was inside the image
  double significance = 0;
  double ambiguity = 1;
  double contrast = 0;        // mean slot response / median profile level
  double residual_rad = 0;    // rms of the refined slots about the turned pattern
  double turn_sigma_rad = 0;  // 1 sigma of turn_rad: residual / sqrt(slots) and noise
};

SlotPattern findSlotPattern(const std::vector<double>& profile,
                            const std::vector<double>& slot_angles_rad, int half_width,
                            const SlotPatternOptions& options = {});

}  // namespace vdock
