/* design.h -- the design store: every key of keys.def with its value.
 *
 * A design is a flat array of numbers indexed by key id (ENUM keys hold their
 * code, BOOL 0/1, INT an integral double; NAN = not set) plus strings for STR
 * keys, and for each key the file line it was set on (0 = default, -1 = set
 * from the command line). The model reads the numbers directly; fitting and
 * sensitivities address them by key id.
 */
#ifndef AB_CORE_DESIGN_H
#define AB_CORE_DESIGN_H

#include <math.h>

#include "autobal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum ab_key_type { AB_T_NUM, AB_T_INT, AB_T_BOOL, AB_T_ENUM, AB_T_STR };
/* PERIODIC: an angle, whose cost repeats every turn (fits spread its starts
 * over a turn and bound it to a turn and a half either way). */
enum ab_key_flags { AB_KF_REQ = 1, AB_KF_OPT = 2, AB_KF_PERIODIC = 4 };

/* ENUM key codes; enums.def pairs each with its text. */
enum ab_drag_law { AB_DRAG_CONSTANT, AB_DRAG_MORRISON, AB_DRAG_WALL, AB_DRAG_TABLE };
/* Families of the generic correction (src/model/correction.c). */
enum ab_corr_family {
  AB_CORR_NONE,
  AB_CORR_ROTOR_HARMONIC,
  AB_CORR_LAB_HARMONIC,
  AB_CORR_SLIP_RACE,
  AB_CORR_SLIP_FLUID,
  AB_CORR_ROTOR_SPEED,
  AB_CORR_TIME,
  AB_CORR_BETA_TIME,
  AB_CORR_BETA_SPEED,
  AB_CORR_ROTOR_SIDE,
  AB_CORR_SUPPORT_LAW,
  AB_CORR_UNBALANCE_TIME,
  AB_CORR_FLUID_SLIP,
  AB_CORR_UNBALANCE_STEP,
  AB_N_CORR_FAMILIES
};
#define AB_CORR_MAX_TERMS 8
enum ab_friction_model {
  AB_FRICTION_NONE,
  AB_FRICTION_COULOMB,
  AB_FRICTION_ROLLING,
  AB_FRICTION_STATIC_ROLLING
};

/* Per-ball keys balls.K.* (all OPT: they default to ball.*). */
#define AB_BALL_KEY_FIELDS(F, K)                                               \
  F(K, MASS, "mass_g", AB_T_NUM, 1e-6, 1e6, "m_b of ball K, g.")            \
  F(K, DIAMETER, "diameter_mm", AB_T_NUM, 1e-3, 1e4, "d of ball K, mm.")    \
  F(K, TRACK_RADIUS, "track_radius_mm", AB_T_NUM, 1e-3, 1e5, "R_b of ball K, mm.") \
  F(K, START_PSI, "start_psi_rad", AB_T_NUM, -1e3, 1e3, "psi of ball K at t = 0, rad.") \
  F(K, RACE, "race", AB_T_INT, 0, AB_MAX_BALLS - 1, "race index of ball K (0-based).")
#define AB_FOR_EACH_BALL(F, G) \
  G(F, 0) G(F, 1) G(F, 2) G(F, 3) G(F, 4) G(F, 5) G(F, 6) G(F, 7)

enum ab_key {
#define KEY(id, name, type, def, lo, hi, flags, doc) AB_KEY_##id,
#define AB_BALL_ENUM_FIELD(K, FIELD, suffix, type, lo, hi, doc) AB_KEY_BALL##K##_##FIELD,
#define AB_BALL_ENUM_ROW(F, K) AB_BALL_KEY_FIELDS(F, K)
#define BALL_KEYS AB_FOR_EACH_BALL(AB_BALL_ENUM_FIELD, AB_BALL_ENUM_ROW)
#include "keys.def"
#undef BALL_KEYS
#undef KEY
  AB_N_KEYS
};
#define AB_BALL_FIELDS 5
/* key id of field f (0 = mass .. 4 = race) of ball k */
#define AB_KEY_BALL_FIELD(k, f) (AB_KEY_BALL0_MASS + (k) * AB_BALL_FIELDS + (f))

typedef struct ab_key_info {
  const char *name;
  int type;
  double def, lo, hi;
  int flags;
  const char *doc;
} ab_key_info;

/* The schema: AB_N_KEYS entries, in key-id order. */
extern const ab_key_info ab_keys[AB_N_KEYS];

/* A measured drive (drive.profile), read by the design loader (io layer)
 * so that the solver never opens files. */
enum { DES_PROFILE_SPEED, DES_PROFILE_ANGLE };
typedef struct des_profile {
  size_t n;        /* samples, 0 = none read */
  double *t;       /* s, t[0] = 0, increasing (malloc'd) */
  double *v;       /* rad/s (SPEED) or rad, unwrapped (ANGLE) (malloc'd) */
  int kind;
  char *source;    /* the drive.profile text it was read for (malloc'd) */
} des_profile;

/* Replace dst by a copy of src; 0, or -1 when out of memory (dst empty). */
int des_profile_copy(des_profile *dst, const des_profile *src);
void des_profile_free(des_profile *p);

struct ab_design {
  double value[AB_N_KEYS];
  char *text[AB_N_KEYS]; /* STR keys (malloc'd) or NULL */
  int line[AB_N_KEYS];   /* source line: 0 default, -1 command line */
  char *path;            /* file the design was read from, or NULL */
  char **warning;        /* ab_design_review's findings (malloc'd), n_warning of them */
  int n_warning;
  des_profile profile;   /* drive.profile, once ab_design_review has read it */
  /* The table drag.table names (ln Re, ln C_D; drag_n rows, malloc'd), read
   * whenever drag.table is set: it always matches text[AB_KEY_DRAG_TABLE]. */
  int drag_n;
  double *drag_log_re, *drag_log_cd;
};

/* Key id of a dotted name, or -1. */
int des_key_id(const char *name);
/* Text of enum code for key id, or NULL. */
const char *des_enum_text(int key, int code);
/* Enum code of text for key id, or -1. */
int des_enum_code(int key, const char *text);

/* Key id closest to an unknown name (edit distance, prefix), or -1 if none
 * is close enough to be worth suggesting. */
int des_suggest(const char *name);
/* Fail with AB_ERR_SCHEMA: "WHERE: key 'NAME': not a design key (did you
 * mean ...?)". where is "FILE:LINE" or "--set KEY=VALUE". Returns the code. */
int des_fail_unknown(ab_ctx *ctx, const char *where, const char *name);
/* Is v allowed for key id (type, enum code, range; NAN only for OPT keys)?
 * AB_OK or a failure whose message starts with where. */
int des_check_number(ab_ctx *ctx, int id, double v, const char *where);
/* Parse text by the type of key id, range-check it and store it with its
 * source line (> 0 file line, -1 command line). Messages start with where.
 * On failure d is unchanged. */
int des_set_text(ab_ctx *ctx, ab_design *d, int id, const char *text,
                 const char *where, int line);
/* Value of field f (0 = mass, 1 = diameter, ...) of ball k: its own key,
 * else the shared ball.* key `shared` (design_limits.c). */
double des_ball_field(const ab_design *d, int k, int field, int shared);
/* Volume of a sphere of diameter d_mm, m^3. */
double des_sphere_m3(double d_mm);
/* Narrow [lo, hi] to the values of key id with which d stays valid, its
 * other values fixed (design_limits.c: every ball denser than the fluid). */
void des_key_limits(const ab_design *d, int id, double *lo, double *hi);
/* ab_design_validate with, for each key id, the line of the file section
 * that holds it (0 = section absent); sect_line may be NULL. Missing keys
 * are reported at that line, or at line 1. */
int des_validate(ab_ctx *ctx, const ab_design *d, const int *sect_line);

/* Append a warning to d (formatted; dropped silently when out of memory:
 * a warning must never turn a good run into a failure). */
void des_warn(ab_design *d, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void des_clear_warnings(ab_design *d);
/* "FILE:LINE" or "--set KEY=VALUE" where key id got its value. */
void des_where_key(const ab_design *d, int id, char *buf, size_t n);
/* rel as seen from the directory of the design's file (d->path): absolute
 * paths and designs without a file give rel unchanged. Returns a malloc'd
 * string the caller frees, or NULL when out of memory (or rel is NULL). */
char *des_resolve_path(const ab_design *d, const char *rel);

/* Read the drag table file at path (already resolved by des_resolve_path)
 * into d, replacing the one held; on failure d is unchanged and the message
 * starts with where and names the table file and line. drag_table.c, which
 * reads only ab_design's fields, never calls design.c. */
int des_drag_table_read(ab_ctx *ctx, ab_design *d, const char *path, const char *where);
void des_drag_table_free(ab_design *d);
/* dst (holding none) gets a copy of src's table: AB_OK or AB_ERR_NOMEM. */
int des_drag_table_copy(const ab_design *src, ab_design *dst);

#endif
