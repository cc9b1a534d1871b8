/* mpi_sweep.c -- `autobal-mpi-sweep`: a fluid sweep over several designs,
 * accelerations and fluids (a catalogue or a density x viscosity grid) on
 * several MPI processes. Built with -DAUTOBAL_MPI=ON.
 *
 * Every (design, acceleration, fluid) is one task. The task list is the
 * same on every rank; rank r evaluates the contiguous block
 * [r N / P, (r + 1) N / P) (with OpenMP threads inside the rank) and rank 0
 * gathers the blocks in task order with MPI_Gatherv. An evaluation depends
 * only on its task, so the numbers are those of one process, bit for bit,
 * whatever P is. Only rank 0 prints.
 */
#include <getopt.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "autobal.h"
#include "core/ctx.h"
#include "design/design_json.h"
#include "design/search.h"
#include "design/sweep.h"

#define MAX_DESIGNS 64
#define MAX_SETS 64
#define POINT_DOUBLES 9 /* dsg_point as doubles on the wire */

static const char *help =
    "usage: autobal-mpi-sweep DESIGN... (--fluids FILE | --grid NRHO,NNU) [--accel LIST]\n"
    "                         [--set KEY=VALUE ...] [--threads N] [--json]\n"
    "\n"
    "Evaluate fluids on designs with MPI processes (mpirun -np P autobal-mpi-sweep ...):\n"
    "every fluid of a catalogue, or a grid over each design's search.* bounds (density\n"
    "linear, viscosity logarithmic), at each acceleration. The numbers are the same for any\n"
    "number of processes and the same as `autobal sweep`.\n"
    "  --fluids FILE   catalogue CSV (name,density_kg_m3,viscosity_mm2_s,source)\n"
    "  --grid R,N      R densities x N viscosities instead of a catalogue\n"
    "  --accel LIST    run-up accelerations, rad/s^2 (default: each design's)\n"
    "  --set KEY=VALUE override a key of every design (repeatable)\n"
    "  --threads N     OpenMP threads per process (default: OpenMP's choice)\n"
    "  --json          print the sweeps as JSON (default: a table)\n";

static void pack(const dsg_point *p, double *w) {
  const double v[POINT_DOUBLES] = {p->density_kg_m3, p->viscosity_mm2_s, p->beta_fl,
                                   p->peak_amplitude_m, p->sync_delay_s, p->residual_amplitude_m,
                                   p->positioning_error_rad, (double)p->synchronised,
                                   (double)p->infeasible};
  memcpy(w, v, sizeof v);
}

static void unpack(const double *w, dsg_point *p) {
  memset(p, 0, sizeof *p);
  p->density_kg_m3 = w[0], p->viscosity_mm2_s = w[1], p->beta_fl = w[2];
  p->peak_amplitude_m = w[3], p->sync_delay_s = w[4], p->residual_amplitude_m = w[5];
  p->positioning_error_rad = w[6], p->synchronised = (int)w[7], p->infeasible = (int)w[8];
}

/* A catalogue of grid fluids over pb's bounds. */
static int grid_catalogue(ab_ctx *ctx, const dsg_problem *pb, int nr, int nn, dsg_catalogue *c) {
  memset(c, 0, sizeof *c);
  c->fluid = calloc((size_t)nr * (size_t)nn, sizeof *c->fluid);
  c->path = strdup("(grid)");
  if (!c->fluid || !c->path) {
    dsg_catalogue_free(c);
    return ab_fail(ctx, AB_ERR_NOMEM, "grid of fluids");
  }
  for (int a = 0; a < nr; a++)
    for (int b = 0; b < nn; b++) {
      dsg_fluid *f = &c->fluid[c->n];
      double u = nr > 1 ? (double)a / (nr - 1) : 0.5, v = nn > 1 ? (double)b / (nn - 1) : 0.5;
      f->density_kg_m3 = pb->rho_min + u * (pb->rho_max - pb->rho_min);
      f->viscosity_mm2_s = pow(10, log10(pb->nu_min) + v * (log10(pb->nu_max) - log10(pb->nu_min)));
      char name[64];
      snprintf(name, sizeof name, "grid %d/%d", a * nn + b + 1, nr * nn);
      f->name = strdup(name);
      f->source = strdup("grid over the design's search bounds");
      if (!f->name || !f->source) {
        dsg_catalogue_free(c);
        return ab_fail(ctx, AB_ERR_NOMEM, "grid of fluids");
      }
      c->n++;
    }
  return AB_OK;
}

typedef struct job {
  const char *path;
  ab_design *d;
  int n_accel;
  dsg_problem pb[DSG_MAX_ACCELS];
  dsg_catalogue grid; /* --grid: per design (its bounds) */
} job;

static int parse_list(const char *text, int *n, double *v) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", text);
  *n = 0;
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    char *end;
    if (*n == DSG_MAX_ACCELS) return -1;
    v[*n] = strtod(tok, &end);
    if (*end || !(v[*n] > 0)) return -1;
    (*n)++;
  }
  return *n ? 0 : -1;
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const char *fluids = NULL, *sets[MAX_SETS];
  int n_sets = 0, json = 0, n_threads = 0, grid_r = 0, grid_n = 0, n_accel = 0, usage = 0;
  double accel[DSG_MAX_ACCELS];
  static const struct option options[] = {
      {"fluids", required_argument, 0, 'f'}, {"grid", required_argument, 0, 'g'},
      {"accel", required_argument, 0, 'a'},  {"set", required_argument, 0, 's'},
      {"threads", required_argument, 0, 't'}, {"json", no_argument, 0, 'j'},
      {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
  opterr = rank == 0;
  int c;
  while (!usage && (c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    switch (c) {
    case 'f': fluids = optarg; break;
    case 'g': usage = sscanf(optarg, "%d,%d", &grid_r, &grid_n) != 2 || grid_r < 1 || grid_n < 1; break;
    case 'a': usage = parse_list(optarg, &n_accel, accel) != 0; break;
    case 's': if (n_sets < MAX_SETS) sets[n_sets++] = optarg; else usage = 1; break;
    case 't': n_threads = atoi(optarg), usage = n_threads < 1; break;
    case 'j': json = 1; break;
    case 'h':
      if (rank == 0) fputs(help, stdout);
      MPI_Finalize();
      return 0;
    default: usage = 1;
    }
  }
  int n_designs = argc - optind;
  if (!usage && (n_designs < 1 || n_designs > MAX_DESIGNS || !fluids == !grid_r)) usage = 1;
  if (usage) {
    if (rank == 0)
      fprintf(stderr, "autobal-mpi-sweep: bad usage (DESIGN... and one of --fluids FILE or "
                      "--grid R,N)\nTry 'autobal-mpi-sweep --help'.\n");
    MPI_Finalize();
    return 2;
  }
  if (!n_accel) accel[0] = NAN, n_accel = 1;

  double t0 = MPI_Wtime();
  ab_ctx *ctx = ab_ctx_create();
  job *jobs = calloc((size_t)n_designs, sizeof *jobs);
  dsg_catalogue cat = {0};
  int status = jobs ? AB_OK : AB_ERR_NOMEM;
  if (status == AB_OK && fluids) status = dsg_catalogue_load(ctx, fluids, &cat);
  for (int i = 0; status == AB_OK && i < n_designs; i++) {
    job *J = &jobs[i];
    J->path = argv[optind + i];
    status = ab_design_load(ctx, J->path, &J->d);
    for (int k = 0; status == AB_OK && k < n_sets; k++) status = ab_design_set_assignment(ctx, J->d, sets[k]);
    if (status == AB_OK && n_sets) status = ab_design_review(ctx, J->d); /* reads drive.profile */
    for (int k = 0; status == AB_OK && rank == 0 && k < ab_design_n_warnings(J->d); k++)
      fprintf(stderr, "autobal-mpi-sweep: warning: %s\n", ab_design_warning(J->d, k));
    for (int a = 0; status == AB_OK && a < n_accel; a++, J->n_accel = a)
      status = dsg_problem_init(ctx, J->d, accel[a], &J->pb[a]);
    if (status == AB_OK && grid_r) status = grid_catalogue(ctx, &J->pb[0], grid_r, grid_n, &J->grid);
  }
  /* every rank read the same files: one failing means all stop */
  int worst = status;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (worst != AB_OK) {
    if (rank == 0)
      fprintf(stderr, "autobal-mpi-sweep: error: %s\n",
              *ab_ctx_errmsg(ctx) ? ab_ctx_errmsg(ctx) : ab_strerror(worst));
    MPI_Finalize();
    return 1;
  }

  /* the task list: design-major, then acceleration, then fluid, then
   * temperature (one without a range) */
  long n_tasks = 0;
  for (int i = 0; i < n_designs; i++)
    for (int a = 0; a < jobs[i].n_accel; a++)
      n_tasks += (long)jobs[i].pb[a].n_temps * (long)(grid_r ? jobs[i].grid.n : cat.n);
  long lo = n_tasks * rank / size, hi = n_tasks * (rank + 1) / size;
  double *mine = malloc((size_t)(hi - lo + 1) * POINT_DOUBLES * sizeof *mine);
  status = mine ? AB_OK : AB_ERR_NOMEM;
  long t = 0;
  for (int i = 0; status == AB_OK && i < n_designs; i++) {
    const dsg_catalogue *C = grid_r ? &jobs[i].grid : &cat;
    for (int a = 0; status == AB_OK && a < jobs[i].n_accel; a++) {
      const dsg_problem *pb = &jobs[i].pb[a];
      long nt = pb->n_temps, block = (long)C->n * nt;
      /* this rank's part of this (design, acceleration) block of tasks */
      long b0 = lo > t ? lo : t, b1 = hi < t + block ? hi : t + block;
      long t_block = t;
      t += block;
      if (b1 <= b0) continue;
      size_t m = (size_t)(b1 - b0);
      double *rho = malloc(m * sizeof *rho), *nu = malloc(m * sizeof *nu);
      dsg_point *pts = malloc(m * sizeof *pts);
      if (!rho || !nu || !pts) status = AB_ERR_NOMEM;
      for (size_t k = 0; status == AB_OK && k < m; k++) {
        long task = b0 - t_block + (long)k;
        const dsg_fluid *f = &C->fluid[task / nt];
        rho[k] = f->density_kg_m3, nu[k] = dsg_fluid_viscosity_at(pb, f, (int)(task % nt));
      }
      if (status == AB_OK) status = dsg_evaluate_batch(ctx, &jobs[i].pb[a], n_threads, m, rho, nu, pts);
      for (size_t k = 0; status == AB_OK && k < m; k++)
        pack(&pts[k], mine + (size_t)(b0 - lo + (long)k) * POINT_DOUBLES);
      free(rho), free(nu), free(pts);
    }
  }
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (worst != AB_OK) {
    if (rank == 0) fprintf(stderr, "autobal-mpi-sweep: error: %s\n", ab_strerror(worst));
    MPI_Finalize();
    return 1;
  }

  /* gather the blocks in rank order, which is task order */
  int *counts = NULL, *displs = NULL;
  double *all = NULL;
  if (rank == 0) {
    counts = malloc((size_t)size * sizeof *counts), displs = malloc((size_t)size * sizeof *displs);
    all = malloc((size_t)(n_tasks + 1) * POINT_DOUBLES * sizeof *all);
    if (!counts || !displs || !all) MPI_Abort(MPI_COMM_WORLD, 1);
    for (int r = 0; r < size; r++) {
      long a = n_tasks * r / size, b = n_tasks * (r + 1) / size;
      counts[r] = (int)((b - a) * POINT_DOUBLES), displs[r] = (int)(a * POINT_DOUBLES);
    }
  }
  MPI_Gatherv(mine, (int)((hi - lo) * POINT_DOUBLES), MPI_DOUBLE, all, counts, displs, MPI_DOUBLE, 0,
              MPI_COMM_WORLD);
  int rc = 0;
  if (rank == 0) {
    ab_buf b = {0};
    json_writer w;
    json_init(&w, &b, 1);
    json_begin_object(&w, NULL);
    json_begin_array(&w, "designs");
    t = 0;
    for (int i = 0; i < n_designs && rc == 0; i++) {
      const dsg_catalogue *C = grid_r ? &jobs[i].grid : &cat;
      dsg_sweep sw[DSG_MAX_ACCELS] = {0};
      size_t most = 1;
      for (int a = 0; a < jobs[i].n_accel; a++)
        if (C->n * (size_t)jobs[i].pb[a].n_temps > most) most = C->n * (size_t)jobs[i].pb[a].n_temps;
      dsg_point *pts = malloc(most * sizeof *pts);
      if (!pts) rc = 1;
      for (int a = 0; rc == 0 && a < jobs[i].n_accel; a++) {
        size_t block = C->n * (size_t)jobs[i].pb[a].n_temps;
        for (size_t k = 0; k < block; k++) unpack(all + (size_t)(t + (long)k) * POINT_DOUBLES, &pts[k]);
        t += (long)block;
        if (dsg_sweep_from_temp_points(ctx, &jobs[i].pb[a], C, pts, &sw[a]) != AB_OK) rc = 1;
      }
      if (rc == 0) {
        json_begin_object(&w, NULL);
        json_string(&w, "design", jobs[i].path);
        json_string(&w, "catalogue", C->path);
        dsg_json_problem(&w, &jobs[i].pb[0]);
        dsg_json_sweeps(&w, jobs[i].n_accel, jobs[i].pb, sw, C);
        json_end_object(&w);
        if (!json) {
          for (int a = 0; a < jobs[i].n_accel; a++)
            printf("%s at %g rad/s^2: %zu fluids, %zu non-dominated, hypervolume %.6g m s\n",
                   jobs[i].path, sw[a].accel_rad_s2, sw[a].n, sw[a].n_front, sw[a].hypervolume_m_s);
        }
      }
      for (int a = 0; a < jobs[i].n_accel; a++) dsg_sweep_free(&sw[a]);
      free(pts);
    }
    json_end_array(&w);
    json_int(&w, "processes", size);
    json_int(&w, "evaluations", n_tasks);
    json_number(&w, "wall_time_s", MPI_Wtime() - t0);
    json_end_object(&w);
    if (rc) fprintf(stderr, "autobal-mpi-sweep: error: %s\n", ab_ctx_errmsg(ctx));
    else if (json) fputs(b.p, stdout);
    else printf("%ld evaluations on %d processes in %.2f s\n", n_tasks, size, MPI_Wtime() - t0);
    ab_buf_free(&b);
  }
  free(all), free(counts), free(displs), free(mine);
  for (int i = 0; i < n_designs; i++) {
    for (int a = 0; a < jobs[i].n_accel; a++) dsg_problem_free(&jobs[i].pb[a]);
    dsg_catalogue_free(&jobs[i].grid);
    ab_design_destroy(jobs[i].d);
  }
  free(jobs);
  dsg_catalogue_free(&cat);
  ab_ctx_destroy(ctx);
  MPI_Finalize();
  return rc;
}
