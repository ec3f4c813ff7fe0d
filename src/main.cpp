// liggghts-epb: the stock LIGGGHTS 3.8 engine plus the epb-dem fix styles.
// Same command line as `liggghts` (the shape of LIGGGHTS's own main.cpp),
// but without -log it opens no log.liggghts: the project's decks write their
// own log into their output folder (the log command), and LIGGGHTS would
// open, and overwrite, ./log.liggghts before the deck's first line.

#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include <unistd.h>

#include "input.h"
#include "lammps.h"
#include "register_fixes.h"

// error->one ends the run through MPI_Abort, which kills the processes
// without flushing stdio: with the screen redirected to a file or a pipe the
// ERROR line was lost, and error->one writes it to the screen only, never to
// the log.  So the screen goes through a stream that passes everything to
// stdout and keeps the last ERROR line, and this MPI_Abort (MPI's profiling
// interface: libliggghts's calls bind to the executable's definition) flushes
// every stdio stream, appends that line to the log file, then aborts.
namespace {

// plain arrays, not std::string: an abort or a flush may come during exit,
// after static destructors have run
LAMMPS_NS::LAMMPS *g_lmp = nullptr;
int g_rank = 0;
const char *g_log_path = "none";          // -log; rank 0 alone holds it open
char g_line[4096], g_error[4096];         // screen line being written, last ERROR line
size_t g_len = 0;

// Whole lines go on to stdout until an ERROR line, the run's last word:
// - on ranks other than 0 that line (error->one's; other errors print on
//   rank 0 alone) waits for MPI_Abort, which prints it once rank 0 has
//   stopped printing, so that it is the output's last line;
// - what follows it is dropped: LIGGGHTS-PUBLIC's error->one prints a "Tip
//   of the day" after it now and then (by rand()), from a std::string
//   already freed, so garbage.
ssize_t screen_write(void *, const char *buf, size_t n) {
  for (size_t k = 0; k < n && !g_error[0]; k++) {
    if (g_len < sizeof g_line - 1) g_line[g_len++] = buf[k];
    if (buf[k] != '\n') continue;
    g_line[g_len] = '\0';
    if (strncmp(g_line, "ERROR", 5) == 0)
      snprintf(g_error, sizeof g_error, "%.*s", static_cast<int>(g_len - 1), g_line);
    if (!g_error[0] || g_rank == 0) fputs(g_line, stdout);
    g_len = 0;
  }
  return static_cast<ssize_t>(n);
}

}  // namespace

extern "C" int MPI_Abort(MPI_Comm comm, int errorcode) {
  fflush(nullptr);
  // error->one's line (error->all writes its own to the log, and closes it)
  if (strncmp(g_error, "ERROR on proc", 13) == 0) {
    if (g_rank != 0) {
      // rank 0 goes on printing until it waits on this rank
      usleep(300000);
      printf("%s\n", g_error);
      fflush(stdout);
    }
    if (g_lmp && g_lmp->logfile) {
      fprintf(g_lmp->logfile, "%s\n", g_error);
      fflush(g_lmp->logfile);
    } else if (g_rank != 0 && strcmp(g_log_path, "none") != 0) {
      // another rank: append to the file rank 0 writes (it waits on this rank)
      if (FILE *f = fopen(g_log_path, "a")) {
        fprintf(f, "%s\n", g_error);
        fclose(f);
      }
    }
  }
  // mpirun forwards a rank's output through a pipe and drops what it has not
  // read when the abort kills the job: give it time to read this rank's line
  if (g_rank != 0) usleep(300000);
  return PMPI_Abort(comm, errorcode);
}

int main(int argc, char **argv) {
  // line-buffered even into a file or pipe: progress shows as it is made
  setvbuf(stdout, nullptr, _IOLBF, 0);
  MPI_Init(&argc, &argv);

  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  g_rank = me;
  bool log_given = false;
  for (int i = 1; i < argc; i++) {
    // LAMMPS prints its stock style lists for -h and exits inside its
    // constructor, so the project's list goes out first.
    if (me == 0 && (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "-help") == 0)) {
      epb::print_project_fixes(stdout);
      fflush(stdout);
    }
    if ((strcmp(argv[i], "-log") == 0 || strcmp(argv[i], "-l") == 0) && i + 1 < argc) {
      g_log_path = argv[i + 1];
      log_given = true;
    }
  }
  // no -log: -log none (the deck's own log command opens its log)
  std::vector<char *> args(argv, argv + argc);
  static char log_flag[] = "-log", log_none[] = "none";
  if (!log_given) {
    args.push_back(log_flag);
    args.push_back(log_none);
  }
  args.push_back(nullptr);

  auto *lmp = new LAMMPS_NS::LAMMPS(static_cast<int>(args.size()) - 1, args.data(), MPI_COMM_WORLD);
  g_lmp = lmp;
  FILE *tee = nullptr;
  if (lmp->screen == stdout) {
    cookie_io_functions_t io = {nullptr, screen_write, nullptr, nullptr};
    tee = fopencookie(nullptr, "w", io);
    if (tee) {
      setvbuf(tee, nullptr, _IOLBF, 0);
      lmp->screen = tee;
    }
  }
  epb::register_project_fixes(lmp);
  lmp->input->file();
  if (tee) {
    fflush(tee);
    lmp->screen = stdout;
    fclose(tee);
    fwrite(g_line, 1, g_len, stdout);  // a last line without its newline
  }
  g_lmp = nullptr;
  delete lmp;

  MPI_Finalize();
  return 0;
}
