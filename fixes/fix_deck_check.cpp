// fix deck_check: decks validate their -var inputs where they read them, so a
// bad value stops the run before anything is built or written, with the
// deck's name, the variable and the value (LIGGGHTS's own variable errors
// name neither the deck nor the user's input).
//
//   fix ID all deck_check DECK NAME VALUE [gt|ge|lt|le LIMIT] ... [integer yes|no] [hint TEXT]
//   fix ID all deck_check DECK NAME WORD one_of WORD1|WORD2|... [hint TEXT]
//   fix ID all deck_check DECK files STEP PATH ...

#include "fix_deck_check.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

#include "comm.h"
#include "error.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

bool parse(const char *text, double &v) {
  char *end = nullptr;
  errno = 0;
  v = std::strtod(text, &end);
  return end != text && *end == '\0' && errno == 0 && std::isfinite(v);
}

bool is_one_of(const std::string &word, const std::string &choices) {
  size_t start = 0;
  while (true) {
    const size_t bar = choices.find('|', start);
    if (choices.compare(start, bar == std::string::npos ? std::string::npos : bar - start, word) == 0) return true;
    if (bar == std::string::npos) return false;
    start = bar + 1;
  }
}

}  // namespace

FixDeckCheck::FixDeckCheck(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  // files STEP PATH...: a deck's shell step (a script) made its files.
  // LAMMPS's shell ignores a command's exit status, so a script that refused
  // its arguments would leave the deck to go on without (or with stale) files.
  if (narg >= 7 && strcmp(arg[4], "files") == 0) {
    for (int i = 6; i < narg; i++) {
      int made = 0;
      if (comm->me == 0) made = access(arg[i], R_OK) == 0;
      MPI_Bcast(&made, 1, MPI_INT, 0, world);
      if (!made)
        error->all(FLERR, (std::string("deck ") + arg[3] + ": shell step '" + arg[5] + "' failed: it made no " +
                           arg[i] + " (its own message is above)")
                              .c_str());
    }
    return;
  }
  if (narg < 6 || (narg - 6) % 2 != 0)
    error->all(FLERR,
               "fix deck_check: usage: fix ID group deck_check DECK NAME VALUE [gt|ge|lt|le LIMIT] ... "
               "[integer yes|no] [hint TEXT] | DECK NAME WORD one_of WORD1|WORD2... [hint TEXT]");
  const std::string where = std::string("deck ") + arg[3] + ": '" + arg[4] + "'";
  // hint TEXT: what to change, for a value the deck computed rather than read
  std::string hint;
  for (int i = 6; i < narg; i += 2)
    if (strcmp(arg[i], "hint") == 0) hint = std::string(": ") + arg[i + 1];
  if (narg >= 8 && strcmp(arg[6], "one_of") == 0) {
    if (narg != 8 && (narg != 10 || strcmp(arg[8], "hint") != 0))
      error->all(FLERR, "fix deck_check: after one_of WORDS only 'hint TEXT' may follow");
    if (!is_one_of(arg[5], arg[7]))
      error->all(FLERR, (where + " must be " + arg[7] + ", got '" + arg[5] + "'" + hint).c_str());
    return;
  }
  double value = 0.0;
  if (!parse(arg[5], value))
    error->all(FLERR, (where + " must be a finite number, got '" + arg[5] + "'").c_str());
  for (int i = 6; i < narg; i += 2) {
    if (strcmp(arg[i], "hint") == 0) continue;
    if (strcmp(arg[i], "integer") == 0) {
      const bool yes = strcmp(arg[i + 1], "yes") == 0;
      if (!yes && strcmp(arg[i + 1], "no") != 0)
        error->all(FLERR, (std::string("fix deck_check: 'integer' must be yes|no, got '") + arg[i + 1] + "'")
                              .c_str());
      if (yes && value != std::floor(value))
        error->all(FLERR, (where + " must be an integer, got '" + arg[5] + "'").c_str());
      continue;
    }
    double limit = 0.0;
    if (!parse(arg[i + 1], limit))
      error->all(FLERR, (std::string("fix deck_check: limit '") + arg[i + 1] + "' is not a number").c_str());
    const char *op = arg[i];
    struct Comparison {
      const char *word, *sign;
      bool holds;
    };
    const Comparison table[] = {{"gt", ">", value > limit},
                                {"ge", ">=", value >= limit},
                                {"lt", "<", value < limit},
                                {"le", "<=", value <= limit}};
    const Comparison *cmp = nullptr;
    for (const Comparison &c : table)
      if (strcmp(op, c.word) == 0) cmp = &c;
    if (!cmp)
      error->all(FLERR,
                 (std::string("fix deck_check: unknown comparison '") + op + "' (gt|ge|lt|le)").c_str());
    const bool ok = cmp->holds;
    const char *sign = cmp->sign;
    if (!ok)
      error->all(FLERR,
                 (where + " must be " + sign + " " + arg[i + 1] + ", got '" + arg[5] + "'" + hint).c_str());
  }
}

int FixDeckCheck::setmask() { return 0; }
