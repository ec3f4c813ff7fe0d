// fix chamber_delete: the screw conveyor of the EPB machine.
//
// How much soil goes is the excavation law's answer (excavation_law.h, one
// file a law): epb (the decks' default) holds the chamber at the ground's own
// earth pressure by a PI servo on the bulkhead pressure; balance holds the
// chamber's particle area at its fill at launch; rate and solid remove a
// prescribed gross or solid area per metre of advance; pressure is a
// proportional servo on the bulkhead pressure.  This fix measures the
// chamber, asks the law, chooses, deletes and counts.
//
// Which particles go: the lowest first (the screw conveyor's intake is at the
// invert of the chamber, against the bulkhead), then the nearest the
// bulkhead, ties broken by atom ID; the soil above stays against the
// bulkhead, whose load is the chamber pressure.  The choice is made
// from the gathered candidates of all ranks, so 1 and N ranks remove the same
// particles.  The chamber is measured and the particles chosen every `every`
// steps in post_integrate; only when some are chosen does the fix make the
// step a reneighbouring one, and they are deleted in its pre_exchange (the
// positions are those of the choice), so no neighbour list or ghost refers to
// a removed particle.  A check that removes nothing costs no neighbour build:
// at the small scene one disc is due every few thousand steps.
//
// The bulkhead's and the cutterhead's forces are read through the machine's
// owner, fix tunnel_advance, whatever the machine's walls are.

#include "fix_chamber_delete.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "epb_args.h"
#include "epb_delete.h"
#include "epb_timer.h"
#include "error.h"
#include "fix_tunnel_advance.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

struct FixChamberDelete::Candidate {
  double z;
  double x;
  double area;
  int tag;
};

using epb_excavation::ChamberReading;

namespace {
// the modes' keywords, in the order of FixChamberDelete::Mode
const char *const MODE_NAMES[] = {"rate", "pressure", "balance", "solid", "epb", nullptr};
// Summed in removal order, the same on any rank count.
template <class C>
double area_of(const std::vector<C> &chamber) {
  double a = 0.0;
  for (const C &c : chamber) a += c.area;
  return a;
}
}  // namespace

FixChamberDelete::FixChamberDelete(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      tunnel_id_(nullptr),
      tunnel_(nullptr),
      pressure_id_(nullptr),
      every_(100),
      mode_(RATE),
      porosity_(-1.0),
      fill_(NAN),
      chamber_area_(NAN),
      start_travelled_(NAN),
      thickness_(1.0),
      target_area_(0.0),
      removed_area_(0.0),
      removed_(0),
      last_travelled_(NAN),
      pressure_(NAN),
      in_chamber_(0) {
  using namespace epb_args;
  double rate = -1.0;
  double p_target = -1.0, gain = 1.0, integral_gain = 4.0;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "tunnel") == 0) {
      tunnel_id_ = strdup(val);
    } else if (strcmp(key, "mode") == 0) {
      mode_ = static_cast<Mode>(choice(error, this, key, val, MODE_NAMES));
    } else if (strcmp(key, "porosity") == 0) {
      porosity_ = number(error, this, key, val, NONNEGATIVE);
      if (porosity_ >= 1.0) fail(error, this, std::string("porosity ") + val + " must be below 1");
    } else if (strcmp(key, "rate") == 0) {
      rate = number(error, this, key, val, NONNEGATIVE);
    } else if (strcmp(key, "every") == 0) {
      every_ = integer(error, this, key, val, 1);
    } else if (strcmp(key, "pressure") == 0) {
      p_target = number(error, this, key, val, POSITIVE);
    } else if (strcmp(key, "gain") == 0) {
      gain = number(error, this, key, val, NONNEGATIVE);
    } else if (strcmp(key, "integral") == 0) {
      integral_gain = number(error, this, key, val, NONNEGATIVE);
    } else if (strcmp(key, "bulkhead") == 0) {
      pressure_id_ = strdup(val);
    } else if (strcmp(key, "thickness") == 0) {
      thickness_ = number(error, this, key, val, POSITIVE);
    } else {
      unknown_keyword(error, this, key);
    }
  }
  if (!tunnel_id_) fail(error, this, "missing required keyword 'tunnel'");
  tunnel_ =
      static_cast<FixTunnelAdvance *>(other_fix(error, modify, this, "tunnel", tunnel_id_, "tunnel_advance"));
  const bool servo = mode_ == PRESSURE || mode_ == EPB;
  if (servo && p_target < 0.0)
    fail(error, this, std::string("mode ") + mode_name() + " needs keyword 'pressure'");
  if (servo && !pressure_id_)
    fail(error, this, std::string("mode ") + mode_name() + " needs keyword 'bulkhead'");
  if ((mode_ == SOLID || mode_ == EPB) && porosity_ < 0.0)
    fail(error, this,
         std::string("mode ") + mode_name() +
             " needs keyword 'porosity' (the ground's planar porosity at the tunnel)");
  if (pressure_id_) find_bulkhead();
  epb_excavation::LawSettings settings{};
  // rate [m2/s] at the machine's speed is area_per_metre * speed
  if (rate >= 0.0) {
    if (tunnel_->speed() <= 0.0 && rate > 0.0)
      fail(error, this, "'rate' needs a machine with speed > 0: removal is tied to the advance");
    settings.area_per_metre = tunnel_->speed() > 0.0 ? rate / tunnel_->speed() : 0.0;
  } else {
    settings.area_per_metre = tunnel_->diameter();  // what the face sweeps
  }
  settings.porosity = porosity_;
  settings.diameter = tunnel_->diameter();
  settings.p_target = p_target;
  settings.gain = gain;
  settings.integral_gain = integral_gain;
  // the makers in the order of Mode (and of MODE_NAMES)
  using Maker = std::unique_ptr<epb_excavation::ExcavationLaw> (*)(const epb_excavation::LawSettings &);
  static const Maker makers[] = {epb_excavation::make_rate_law, epb_excavation::make_pressure_law,
                                 epb_excavation::make_balance_law, epb_excavation::make_solid_law,
                                 epb_excavation::make_epb_law};
  law_ = makers[mode_](settings);

  restart_global = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  scalar_flag = 1;  // particles removed
  vector_flag = 1;
  // removed, area removed, target area, pressure, in chamber, deficit,
  // chamber area, excavation ratio, fill, target pressure, face support,
  // chamber solid fraction, own time [s] (last, as every fix's)
  size_vector = 13;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
}

FixChamberDelete::~FixChamberDelete() {
  free(tunnel_id_);
  free(pressure_id_);
}

// with a bulkhead the fix also samples its force every step (END_OF_STEP)
int FixChamberDelete::setmask() {
  const int always = POST_INTEGRATE | PRE_EXCHANGE;
  return pressure_id_ ? always | END_OF_STEP : always;
}

void FixChamberDelete::init() {
  epb_args::require_unchanged(error, modify, this, tunnel_id_, tunnel_);
  if (pressure_id_ && modify->find_fix(pressure_id_) < 0)
    epb_args::fail(error, this, std::string("bulkhead mesh fix '") + pressure_id_ + "' was deleted");
  if (pressure_id_) find_bulkhead();
  if (!atom->radius_flag) epb_args::fail(error, this, "needs atom_style sphere");
}

void FixChamberDelete::setup(int /*vflag*/) {
  // the advance made before this fix existed was not imported by it; kept
  // across runs and restarts so that no advance between runs is dropped
  if (std::isnan(last_travelled_)) last_travelled_ = tunnel_->travelled();
  if (std::isnan(start_travelled_)) start_travelled_ = tunnel_->travelled();
  // the chamber as the machine was placed (tunnel_advance clears its
  // footprint in setup_pre_exchange, before this): full of soil
  if (std::isnan(fill_)) {
    fill_ = chamber_area_ = area_of(gather_chamber());
    if (mode_ == BALANCE && comm->me == 0) {
      char msg[200];
      snprintf(msg, sizeof msg,
               "fix chamber_delete %s: balance mode holds the chamber's fill, %.9g m2 of particles\n", id,
               fill_);
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
    if (mode_ == EPB && comm->me == 0) {
      char msg[240];
      snprintf(msg, sizeof msg,
               "fix chamber_delete %s: epb mode holds the chamber at %.9g Pa; nothing is removed until the "
               "bulkhead first reaches it\n",
               id, law_->pressure_target());
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
    }
  }
  next_check_ = (update->ntimestep / every_ + 1) * every_;
  next_reneighbor = -1;
  pending_.clear();
  check_nothing_lost();
}

bigint FixChamberDelete::particles_now() const {
  bigint mine = atom->nlocal, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return all;
}

// The tunnel deck must ignore lost atoms (this fix deletes them), so
// LIGGGHTS would drop a particle that leaves the box without a word: every
// particle not removed by this fix must still be there.
void FixChamberDelete::check_nothing_lost() {
  const bigint now = particles_now();
  if (expected_ >= 0 && now != expected_)
    epb_args::fail(error, this,
                   std::to_string(expected_ - now) + " particle(s) left the simulation box by step " +
                       std::to_string(update->ntimestep) + " (lost, not excavated): " + std::to_string(now) +
                       " present, " + std::to_string(expected_) + " expected");
  expected_ = now;
}

// The bulkhead force of a chamber a few particles long jumps between zero and
// several times its mean from one step to the next: the servo and the output
// use its mean since the last removal, sampled here every step.
void FixChamberDelete::end_of_step() {
  epb_timer::Scope timing(self_seconds_);
  const double p = chamber_pressure();
  if (!std::isfinite(p)) return;
  pressure_sum_ += p;
  pressure_samples_++;
  const double s = face_support();
  if (std::isfinite(s)) support_sum_ += s;
}

double FixChamberDelete::mean_pressure() {
  if (pressure_samples_ == 0) {
    support_ = face_support();
    return chamber_pressure();
  }
  const double mean = pressure_sum_ / pressure_samples_;
  support_ = support_sum_ / pressure_samples_;
  pressure_sum_ = 0.0;
  support_sum_ = 0.0;
  pressure_samples_ = 0;
  return mean;
}

// The bulkhead is a mesh/surface/stress fix, or the part named bulkhead of a
// fix wall/disc2d machine; either way one of the machine's parts, whose
// force fix tunnel_advance gives.
void FixChamberDelete::find_bulkhead() {
  Fix *walls = epb_args::other_fix(error, modify, this, "bulkhead", pressure_id_, "");
  const bool segments = strcmp(walls->style, "wall/disc2d") == 0;
  if (!segments && strcmp(walls->style, "mesh/surface/stress") != 0)
    epb_args::fail(error, this,
                   std::string("'bulkhead' fix '") + pressure_id_ + "' is style " + walls->style +
                       ", expected mesh/surface/stress or wall/disc2d");
  bulkhead_part_ = segments ? "bulkhead" : pressure_id_;
  if (!tunnel_->has_part(bulkhead_part_))
    epb_args::fail(error, this,
                   std::string("'bulkhead' fix '") + pressure_id_ + "' " +
                       (segments ? "(wall/disc2d) has no part named bulkhead" : "is not a mesh of fix ") +
                       (segments ? "" : std::string(tunnel_id_)));
  // the cutterhead's part has the same name in both kinds of machine
  cutter_part_ = "cutterhead";
  if (!tunnel_->has_part(cutter_part_)) cutter_part_.clear();
}

// [Pa] the soil's normal force on a machine part over D x thickness
double FixChamberDelete::part_pressure(const std::string &part) {
  if (part.empty()) return NAN;
  return std::fabs(tunnel_->part_force_x(part)) / (tunnel_->diameter() * thickness_);
}

double FixChamberDelete::chamber_pressure() {
  if (!pressure_id_) return NAN;
  return part_pressure(bulkhead_part_);
}

// [Pa] the machine's push on the soil ahead: the cutterhead's and the
// bulkhead's x forces from the soil summed (the chamber's soil pushes the
// two apart, so its part cancels) over D x thickness; NaN without a
// cutterhead part
double FixChamberDelete::face_support() {
  if (!pressure_id_ || cutter_part_.empty()) return NAN;
  const double fx = tunnel_->part_force_x(cutter_part_) + tunnel_->part_force_x(bulkhead_part_);
  return -fx / (tunnel_->diameter() * thickness_);
}

void FixChamberDelete::post_integrate() {
  epb_timer::Scope timing(self_seconds_);
  if (next_check_ != update->ntimestep) return;
  next_check_ = update->ntimestep + every_;

  const double advance = tunnel_->travelled() - last_travelled_;
  last_travelled_ = tunnel_->travelled();
  pressure_ = mean_pressure();
  check_nothing_lost();
  const std::vector<Candidate> chamber = gather_chamber();
  in_chamber_ = static_cast<int>(chamber.size());
  const double held = area_of(chamber);
  const ChamberReading reading{advance, pressure_, held, fill_, removed_area_, target_area_};
  target_area_ = law_->target_area(reading);
  const double taken = choose(chamber, target_area_ - removed_area_);
  removed_area_ += taken;
  in_chamber_ -= static_cast<int>(pending_.size());
  chamber_area_ = held - taken;
  // the same choice on every rank: all of them reneighbour, or none
  if (!pending_.empty()) next_reneighbor = update->ntimestep;
}

void FixChamberDelete::pre_exchange() {
  epb_timer::Scope timing(self_seconds_);
  if (next_reneighbor != update->ntimestep || pending_.empty()) return;
  std::vector<int> local;
  for (int i = 0; i < atom->nlocal; i++)
    if (std::binary_search(pending_.begin(), pending_.end(), atom->tag[i])) local.push_back(i);
  const bigint gone = epb_delete::delete_local(lmp, local);
  removed_ += gone;
  expected_ -= gone;
  pending_.clear();
}

// Solid area removed over the solid area of the undisturbed ground the face
// has swept since this fix first ran, (1 - n) D x travel; -1 without
// 'porosity' or before any advance.
double FixChamberDelete::excavation_ratio() {
  const double swept = tunnel_->diameter() * (tunnel_->travelled() - start_travelled_);
  if (porosity_ < 0.0 || !(swept > 0.0)) return -1.0;
  return removed_area_ / ((1.0 - porosity_) * swept);
}

std::vector<FixChamberDelete::Candidate> FixChamberDelete::gather_chamber() {
  double **x = atom->x;
  double *r = atom->radius;
  std::vector<Candidate> mine;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && tunnel_->in_chamber(x[i][0], x[i][2]))
      mine.push_back({x[i][2], x[i][0], M_PI * r[i] * r[i], atom->tag[i]});

  // gather every rank's candidates (the chamber holds few particles)
  const int nprocs = comm->nprocs;
  const int W = 4;  // doubles per candidate
  int nmine = static_cast<int>(mine.size()) * W;
  std::vector<int> counts(nprocs), displs(nprocs);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = total;
    total += counts[p];
  }
  std::vector<double> send(nmine), recv(total);
  for (size_t k = 0; k < mine.size(); k++) {
    send[W * k] = mine[k].z;
    send[W * k + 1] = mine[k].x;
    send[W * k + 2] = mine[k].area;
    send[W * k + 3] = mine[k].tag;
  }
  MPI_Allgatherv(send.data(), nmine, MPI_DOUBLE, recv.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 world);
  std::vector<Candidate> all(total / W);
  for (size_t k = 0; k < all.size(); k++)
    all[k] = {recv[W * k], recv[W * k + 1], recv[W * k + 2], static_cast<int>(recv[W * k + 3])};
  std::sort(all.begin(), all.end(), [](const Candidate &a, const Candidate &b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.x != b.x) return a.x < b.x;
    return a.tag < b.tag;
  });
  return all;
}

// Chooses chamber particles, lowest first, towards area_wanted (their tags,
// sorted, in pending_); returns their area.
double FixChamberDelete::choose(const std::vector<Candidate> &chamber, double area_wanted) {
  pending_.clear();
  if (area_wanted <= 0.0) return 0.0;
  // take particles while the next one brings the removed area nearer the
  // target than leaving it: the running error stays within half a particle
  double taken = 0.0;
  for (const Candidate &c : chamber) {
    if (taken + 0.5 * c.area > area_wanted) break;
    taken += c.area;
    pending_.push_back(c.tag);
  }
  std::sort(pending_.begin(), pending_.end());
  return taken;
}

// The record starts with its version, a negative number: a record of
// version 1 (no version field) starts with the target area, never negative.
// Version 2 adds the pressure servo's state (its running sum, sample count
// and last mean) and the particle count, so a resumed run takes the same
// servo decisions as a straight one; version 3 the balance fill, the
// chamber area and the travel at the drive's start; version 4 the law's own
// state (its count first); version 5 the face support's running sum (its
// samples are the pressure's) and last mean before the law's state.  A
// record of version 3 or 4 resumes with the support's sum at zero and its
// mean unknown: the first interval's face support (an output) reads low.
namespace {
const double VERSION_3 = -3.0;
const double VERSION_4 = -4.0;
const double VERSION_5 = -5.0;
const int VERSION_3_SIZE = 13;
}  // namespace

void FixChamberDelete::write_restart(FILE *fp) {
  const std::vector<double> law = law_->state();
  std::vector<double> list = {VERSION_5,
                              target_area_,
                              removed_area_,
                              static_cast<double>(removed_),
                              last_travelled_,
                              pressure_sum_,
                              static_cast<double>(pressure_samples_),
                              pressure_,
                              static_cast<double>(expected_),
                              static_cast<double>(in_chamber_),
                              fill_,
                              chamber_area_,
                              start_travelled_,
                              support_sum_,
                              support_,
                              static_cast<double>(law.size())};
  list.insert(list.end(), law.begin(), law.end());
  if (comm->me == 0) {
    int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

void FixChamberDelete::restart(char *buf) {
  const double *list = reinterpret_cast<double *>(buf);
  if (list[0] != VERSION_3 && list[0] != VERSION_4 && list[0] != VERSION_5)
    epb_args::fail(error, this,
                   "restart record is of an older version (without the balance fill or the pressure "
                   "servo's state): resume from a restart this version wrote, or start from the ground");
  const size_t law_size = law_->state().size();
  const bool v5 = list[0] == VERSION_5;
  // where the law's count is: after the version-3 fields (4), after the support's two (5)
  const int law_at = VERSION_3_SIZE + (v5 ? 2 : 0);
  const size_t saved = list[0] == VERSION_3 ? 0 : static_cast<size_t>(list[law_at]);
  if (saved != law_size)
    epb_args::fail(error, this,
                   "restart record holds " + std::to_string(saved) + " value(s) of an excavation law, mode " +
                       mode_name() + " keeps " + std::to_string(law_size) +
                       ": resume with the excavation the case was started with");
  target_area_ = list[1];
  removed_area_ = list[2];
  removed_ = static_cast<bigint>(list[3]);
  last_travelled_ = list[4];
  pressure_sum_ = list[5];
  pressure_samples_ = static_cast<bigint>(list[6]);
  pressure_ = list[7];
  expected_ = static_cast<bigint>(list[8]);
  in_chamber_ = static_cast<int>(list[9]);
  fill_ = list[10];
  chamber_area_ = list[11];
  start_travelled_ = list[12];
  support_sum_ = v5 ? list[VERSION_3_SIZE] : 0.0;
  support_ = v5 ? list[VERSION_3_SIZE + 1] : NAN;
  if (saved) law_->set_state(std::vector<double>(list + law_at + 1, list + law_at + 1 + saved));
}

const char *FixChamberDelete::mode_name() const { return MODE_NAMES[mode_]; }

double FixChamberDelete::compute_scalar() { return static_cast<double>(removed_); }

double FixChamberDelete::compute_vector(int n) {
  switch (n) {
    case 0:
      return static_cast<double>(removed_);
    case 1:
      return removed_area_;
    case 2:  // balance: what the face had brought in at the last removal
      return target_area_ + law_->nominal_area_per_metre() * (tunnel_->travelled() - last_travelled_);
    case 3:  // mean over the last removal interval; -1: no bulkhead mesh given
      return std::isfinite(pressure_) ? pressure_ : -1.0;
    case 4:
      return in_chamber_;
    case 5:
      return compute_vector(2) - removed_area_;
    case 6:
      return chamber_area_;
    case 7:
      return excavation_ratio();
    case 8:
      return fill_;
    case 9:  // -1: the law holds no pressure
      return std::isfinite(law_->pressure_target()) ? law_->pressure_target() : -1.0;
    case 10:  // mean over the last removal interval; -1: no bulkhead or cutterhead
      return std::isfinite(support_) ? support_ : -1.0;
    case 11:  // the chamber's particle area over its own, D x chamber length
      return chamber_area_ / (tunnel_->diameter() * (tunnel_->face() - tunnel_->bulkhead()));
    default:
      return epb_timer::slowest_rank(self_seconds_, world);
  }
}
