// Argument parsing for the epb-dem fixes: every bad value stops the run with
// one line that names the fix, the argument and the value.  fail() is for
// conditions every rank agrees on (error->all), fail_one() for what one rank
// finds in its own particles (error->one).
// Header-only, so the fixes still compile as plain sources in a LIGGGHTS tree.
#ifndef EPB_ARGS_H
#define EPB_ARGS_H

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "error.h"
#include "fix.h"
#include "modify.h"

namespace LAMMPS_NS {
namespace epb_args {

enum Bound { ANY, NONNEGATIVE, POSITIVE };

inline std::string fix_name(const Fix *fix) { return std::string("fix ") + fix->style + " " + fix->id; }

// A number in its shortest form (%g: 0.01, not std::to_string's 0.010000).
inline std::string num(double v) {
  char text[32];
  snprintf(text, sizeof text, "%g", v);
  return text;
}

[[noreturn]] inline void fail(Error *error, const Fix *fix, const std::string &what) {
  const std::string msg = fix_name(fix) + ": " + what;
  error->all(FLERR, msg.c_str());
  std::abort();  // not reached: Error::all exits
}

// A condition one rank finds in its own particles: error->one stops the run
// from that rank alone (MPI_Abort), where a collective error->all reached by
// only some ranks would hang.  Name the particle (its ID) and the value.
[[noreturn]] inline void fail_one(Error *error, const Fix *fix, const std::string &what) {
  const std::string msg = fix_name(fix) + ": " + what;
  error->one(FLERR, msg.c_str());
  std::abort();  // not reached: Error::one aborts
}

// The value after keyword `key` at arg[i]; stops when it is missing.
inline const char *value_of(Error *error, const Fix *fix, int narg, char **arg, int i, const char *key) {
  if (i >= narg) fail(error, fix, std::string("missing value for '") + key + "'");
  return arg[i];
}

// A finite number within `bound`, else a one-line error naming key and value.
inline double number(Error *error, const Fix *fix, const char *key, const char *text, Bound bound = ANY) {
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  const bool parsed = end != text && *end == '\0' && errno == 0;
  if (!parsed || !std::isfinite(v))
    fail(error, fix, std::string("'") + key + "' must be a finite number, got '" + text + "'");
  if (bound == POSITIVE && !(v > 0.0))
    fail(error, fix, std::string("'") + key + "' must be > 0, got '" + text + "'");
  if (bound == NONNEGATIVE && v < 0.0)
    fail(error, fix, std::string("'") + key + "' must be >= 0, got '" + text + "'");
  return v;
}

// A whole number >= lo, else a one-line error naming key and value.
inline int integer(Error *error, const Fix *fix, const char *key, const char *text, int lo) {
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < lo || v > 2000000000L)
    fail(error, fix,
         std::string("'") + key + "' must be an integer >= " + std::to_string(lo) + ", got '" + text + "'");
  return static_cast<int>(v);
}

// One of the words in `choices` (a null-terminated list); returns its index.
inline int choice(Error *error, const Fix *fix, const char *key, const char *text,
                  const char *const *choices) {
  std::string allowed;
  for (int k = 0; choices[k]; k++) {
    if (std::strcmp(text, choices[k]) == 0) return k;
    allowed += (k ? "|" : "") + std::string(choices[k]);
  }
  fail(error, fix, std::string("'") + key + "' must be " + allowed + ", got '" + text + "'");
}

// The fix with ID `fix_id` whose style starts with `style_prefix`.
inline Fix *other_fix(Error *error, Modify *modify, const Fix *fix, const char *key, const char *fix_id,
                      const char *style_prefix) {
  const int i = modify->find_fix(fix_id);
  if (i < 0) fail(error, fix, std::string("'") + key + "' names no fix: '" + fix_id + "'");
  Fix *other = modify->fix[i];
  if (std::strncmp(other->style, style_prefix, std::strlen(style_prefix)) != 0)
    fail(error, fix,
         std::string("'") + key + "' fix '" + fix_id + "' is style " + other->style + ", expected " +
             style_prefix);
  return other;
}

// Stops when the fix `ref_id` that `fix` holds a pointer to (`held`) has been
// deleted or redefined since: the pointer would dangle.
inline void require_unchanged(Error *error, Modify *modify, const Fix *fix, const char *ref_id,
                              const Fix *held) {
  const int i = modify->find_fix(ref_id);
  if (i < 0 || modify->fix[i] != held)
    fail(error, fix, std::string("fix '") + ref_id + "' was deleted or replaced");
}

// Stops when a fix that adds forces (POST_FORCE) is defined after `fix`,
// which needs the whole force sum; `last` says what to define last.
inline void require_last_force_fix(Error *error, Modify *modify, const Fix *fix, const char *last) {
  bool after = false;
  for (int i = 0; i < modify->nfix; i++) {
    if (modify->fix[i] == fix)
      after = true;
    else if (after && (modify->fmask[i] & (FixConst::POST_FORCE | FixConst::POST_FORCE_RESPA)))
      fail(error, fix,
           std::string("fix ") + modify->fix[i]->id + " (" + modify->fix[i]->style +
               ") adds forces and is defined after it: define " + last + " last");
  }
}

inline void unknown_keyword(Error *error, const Fix *fix, const char *text) {
  fail(error, fix, std::string("unknown keyword '") + text + "'");
}

}  // namespace epb_args
}  // namespace LAMMPS_NS

#endif
