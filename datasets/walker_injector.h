// Labelled people added to a real laser log: a moving robot's own ghosts (drift, clutter,
// grazing walls) with walkers whose positions are known, for precision and recall of the
// laser tracker at 0.5 m on a moving robot (docs/GRID.md, "Walkers added to real logs").
// The shared logs of moving robots carry no labels, and the simulator's worlds have none
// of a real building's ghosts; this joins the two.
//
// Where the walkers walk: along the robot's own path (the laser positions of the log, in
// their order; the robot drove there, so it is free floor), each at a lateral offset from
// it (wandering about that offset), at a constant speed, from a seeded place and
// direction, turning back at either end of the path. A walker is two leg discs across its
// walking direction with a gait: each leg stands still on the floor for stance_fraction
// of a gait cycle and swings forward in the rest, the two half a cycle apart, so that one
// leg of a walker is static by the grid's Eq. 3 half the time, as on real logs (the
// simulator's walkers have no gait). A standing foot stays put where the line bends and
// where the walker turns back.
//
// Each beam of each scan returns the nearest leg in front of the log's own return (or in
// place of a no-return or invalid reading) with Gaussian range noise. The ground truth is
// each walker hit by at least min_visible_beams beams, at its body centre, in the scan's
// laser frame and in the log's (odometry) frame. Deterministic from (scans, options).
#pragma once

#include <cstdint>
#include <vector>

#include "common/laser_scan.h"
#include "datasets/simulator.h"

namespace lookout::datasets {

struct WalkerInjectionOptions {
  int walkers = 4;
  uint64_t seed = 1;
  double min_speed_mps = 0.5, max_speed_mps = 1.5;  // each walker's, uniform
  double min_offset_m = 0.6, max_offset_m = 1.0;    // |lateral offset| from the robot's path, uniform, either side
  // The offset wanders by up to this either way, a sine of wander_wavelength_m of walking
  // (seeded phase), so that a walker's passes do not tread the same cells: a leg's
  // footprints (static while it stands) would make the next pass's cells static neighbours.
  double wander_m = 0.2, wander_wavelength_m = 6.0;
  double gait_cycle_m = 0.8;     // body travel per gait cycle (two steps)
  double stance_fraction = 0.6;  // of a cycle a leg stands still
  double leg_spacing_m = 0.2;    // across the walking direction, centre to centre
  double leg_radius_m = 0.06;
  double range_noise_m = 0.01;   // standard deviation, on the legs' returns only
  int min_visible_beams = 3;

  // Throws std::invalid_argument naming the field and value that are wrong.
  void Validate() const;
};

// Leg `leg` (0 or 1) of a walker that has walked `walked_m`: its offset from the body
// centre along the walking direction [m]. The foot (walked_m + offset) stands still for
// stance_fraction of each gait cycle; the offset's mean over a cycle is 0.
double LegOffsetAlong(double walked_m, int leg, const WalkerInjectionOptions& options);

// The scans with the walkers' returns (index = the scan's position in `scans`) and the
// visible walkers of each. Throws std::invalid_argument when the options are wrong, when
// there are fewer than 2 scans, when the timestamps do not increase (naming the scan) or
// when the laser travels less than 1 m in all (no path to walk along).
std::vector<SimulatedScan> InjectWalkers(const std::vector<LaserScan>& scans,
                                         const WalkerInjectionOptions& options);

}  // namespace lookout::datasets
