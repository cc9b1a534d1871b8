/* test_design.c -- the design store and the YAML reader.
 *
 * The reference design loads with the paper's numbers; each defective file
 * (written to a temporary directory from variants of one valid design below)
 * fails with its code and a message naming the file, the line and the key;
 * --set assignments override and refuse; the schema and enum tables are
 * complete. AUTOBAL_SOURCE_DIR (tests/CMakeLists.txt) locates designs/.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "autobal.h"
#include "core/design.h"
#include "io/design_yaml.h"

/* A small valid design; variants replace one of its lines. */
static const char base_design[] =
    "# a valid design\n"
    "name: test rig\n"
    "rotor:\n"
    "  mass_kg: 2.90\n"
    "  unbalance_g_mm: 512\n"
    "  natural_frequency_rad_s: 50\n"
    "ball:\n"
    "  mass_g: 7.6\n"
    "  diameter_mm: 12.27\n"
    "  track_radius_mm: 74.6\n"
    "fluid:   # the paper's oil\n"
    "  density_kg_m3: 760\n"
    "  viscosity_mm2_s: 0.65\n"
    "  volume_ml: 60\n"
    "  beta_fl: 720e-6\n"
    "drag:\n"
    "  law: wall\n"
    "drive:\n"
    "  accel_rad_s2: 6\n"
    "  nominal_rad_s: 70\n"
    "  end_s: 25\n";

typedef struct fixture {
  char dir[256]; /* temporary directory of this run */
  ab_ctx *ctx;
} fixture;

static int setup(void **state) {
  fixture *fx = calloc(1, sizeof *fx);
  if (!fx) return -1;
  const char *tmp = getenv("TMPDIR");
  snprintf(fx->dir, sizeof fx->dir, "%s/autobal-test-design-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(fx->dir) || !(fx->ctx = ab_ctx_create())) {
    free(fx);
    return -1;
  }
  *state = fx;
  return 0;
}

static int teardown(void **state) {
  fixture *fx = *state;
  rmdir(fx->dir); /* every test removes the files it wrote */
  ab_ctx_destroy(fx->ctx);
  free(fx);
  return 0;
}

static const char *source_dir(void) {
  const char *s = getenv("AUTOBAL_SOURCE_DIR");
  return s && *s ? s : ".";
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  assert_int_equal(fputs(text, f) >= 0, 1);
  assert_int_equal(fclose(f), 0);
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  char *buf = malloc(1 << 16);
  assert_non_null(buf);
  size_t n = fread(buf, 1, (1 << 16) - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* 1-based number of the line where needle first starts a line of text
 * (needle may span several lines), or 0. */
static int line_of(const char *text, const char *needle) {
  size_t len = strlen(needle);
  int no = 1;
  for (const char *p = text; *p; p++) {
    if ((p == text || p[-1] == '\n') && strncmp(p, needle, len) == 0 &&
        (p[len] == '\n' || p[len] == '\0'))
      return no;
    no += *p == '\n';
  }
  return 0;
}

/* base_design with the line equal to find replaced by repl (NULL: removed).
 * Caller frees. */
static char *variant(const char *find, const char *repl) {
  const char *at = strstr(base_design, find);
  assert_non_null(at);
  size_t head = (size_t)(at - base_design), cut = strlen(find) + 1; /* with its '\n' */
  size_t n = sizeof base_design + (repl ? strlen(repl) + 1 : 0);
  char *out = malloc(n);
  assert_non_null(out);
  snprintf(out, n, "%.*s%s%s%s", (int)head, base_design, repl ? repl : "", repl ? "\n" : "",
           at + cut);
  return out;
}

/* Message must hold "PATH:LINE:" and "'KEY'". */
static void assert_names(const char *msg, const char *path, int line, const char *key) {
  char want[512];
  assert_non_null(strstr(msg, path));
  if (line > 0) {
    snprintf(want, sizeof want, "%s:%d:", path, line);
    if (!strstr(msg, want)) fail_msg("message '%s' does not name '%s'", msg, want);
  }
  if (key) {
    snprintf(want, sizeof want, "'%s'", key);
    if (!strstr(msg, want)) fail_msg("message '%s' does not name key %s", msg, want);
  }
}

static void test_reference_design(void **state) {
  fixture *fx = *state;
  char path[512];
  snprintf(path, sizeof path, "%s/designs/lab-centrifuge.yaml", source_dir());
  ab_design *d = NULL;
  int rc = ab_design_load(fx->ctx, path, &d);
  if (rc) fail_msg("%s", ab_ctx_errmsg(fx->ctx));
  double v;
  assert_int_equal(ab_design_get_number(fx->ctx, d, "fluid.beta_fl", &v), AB_OK);
  assert_true(v == 720e-6);
  assert_int_equal(ab_design_get_number(fx->ctx, d, "rotor.unbalance_g_mm", &v), AB_OK);
  assert_true(v == 512);
  assert_true(d->value[AB_KEY_FLUID_DENSITY] == 760);
  assert_true(d->value[AB_KEY_DRAG_LAW] == AB_DRAG_WALL);
  assert_true(d->value[AB_KEY_FRICTION_MODEL] == AB_FRICTION_COULOMB);
  assert_true(d->value[AB_KEY_VM_ON] == 1);
  assert_true(d->value[AB_KEY_SOLVER_MAX_STEPS] == 100000);
  assert_true(isnan(d->value[AB_KEY_ROTOR_STIFFNESS])); /* derived from omega_1 */
  assert_non_null(d->text[AB_KEY_NAME]);
  assert_true(d->line[AB_KEY_FLUID_BETA] > 1);
  assert_int_equal(d->line[AB_KEY_DRAG_CD], 0); /* default */
  assert_string_equal(ab_design_path(d), path);

  char *csv = des_resolve_path(d, "table.csv");
  char want[600];
  snprintf(want, sizeof want, "%s/designs/table.csv", source_dir());
  assert_string_equal(csv, want);
  free(csv);
  csv = des_resolve_path(d, "/abs/table.csv");
  assert_string_equal(csv, "/abs/table.csv");
  free(csv);

  ab_design *c = NULL;
  assert_int_equal(ab_design_copy(fx->ctx, d, &c), AB_OK);
  assert_int_equal(ab_design_set_number(fx->ctx, c, "fluid.beta_fl", 1e-3), AB_OK);
  assert_true(d->value[AB_KEY_FLUID_BETA] == 720e-6);
  assert_string_equal(c->text[AB_KEY_NAME], d->text[AB_KEY_NAME]);
  assert_ptr_not_equal(c->text[AB_KEY_NAME], d->text[AB_KEY_NAME]);
  assert_string_equal(ab_design_path(c), path);
  ab_design_destroy(c);
  ab_design_destroy(d);
}

typedef struct bad_case {
  const char *file;
  const char *find; /* line of base_design to replace */
  const char *repl; /* replacement (NULL: remove the line) */
  int code;
  const char *key;     /* key the message must name */
  const char *at_line; /* line of the written file the message must name */
} bad_case;

static const bad_case bad_cases[] = {
    {"unknown-key.yaml", "  mass_kg: 2.90", "  mass_kg: 2.90\n  masss_kg: 1", AB_ERR_SCHEMA,
     "rotor.masss_kg", "  masss_kg: 1"},
    {"bad-type.yaml", "  density_kg_m3: 760", "  density_kg_m3: abc", AB_ERR_SCHEMA,
     "fluid.density_kg_m3", "  density_kg_m3: abc"},
    {"mapping-for-number.yaml", "  mass_g: 7.6", "  mass_g:\n    value: 7.6", AB_ERR_SCHEMA,
     "ball.mass_g", "  mass_g:"},
    {"bad-enum.yaml", "  law: wall", "  law: fast", AB_ERR_SCHEMA, "drag.law", "  law: fast"},
    {"fluid-denser.yaml", "  density_kg_m3: 760", "  density_kg_m3: 8000", AB_ERR_UNPHYSICAL,
     "fluid.density_kg_m3", "  density_kg_m3: 8000"},
    {"fluid-floats-ball.yaml", "  diameter_mm: 12.27", "  diameter_mm: 30", AB_ERR_UNPHYSICAL,
     "fluid.density_kg_m3", "  density_kg_m3: 760"},
    {"negative-mass.yaml", "  mass_kg: 2.90", "  mass_kg: -2.90", AB_ERR_UNPHYSICAL,
     "rotor.mass_kg", "  mass_kg: -2.90"},
    {"missing-key.yaml", "  mass_kg: 2.90", NULL, AB_ERR_SCHEMA, "rotor.mass_kg", "rotor:"},
    {"no-stiffness.yaml", "  natural_frequency_rad_s: 50", NULL, AB_ERR_SCHEMA,
     "rotor.natural_frequency_rad_s", "rotor:"},
    {"syntax.yaml", "  beta_fl: 720e-6", "  beta_fl: 720e-6: 3", AB_ERR_PARSE, "fluid.beta_fl",
     "  beta_fl: 720e-6: 3"},
    {"duplicate.yaml", "  volume_ml: 60", "  volume_ml: 60\n  volume_ml: 61", AB_ERR_SCHEMA,
     "fluid.volume_ml", "  volume_ml: 61"},
    {"duplicate-section.yaml", "drive:", "rotor:\n  damping_ratio: 0.1\ndrive:", AB_ERR_SCHEMA,
     "rotor", "rotor:\n  damping_ratio: 0.1"},
    {"table-no-file.yaml", "  law: wall", "  law: table", AB_ERR_SCHEMA, "drag.law",
     "  law: table"},
    {"races.yaml", "  track_radius_mm: 74.6", "  track_radius_mm: 74.6\n  races: 2", AB_ERR_SCHEMA,
     "ball.races", "  races: 2"},
    {"ball-list.yaml", "drag:", "balls:\n  - mass_g: 7.6\n  - mass_g: -1\ndrag:", AB_ERR_UNPHYSICAL,
     "balls.1.mass_g", "  - mass_g: -1"},
    {"section-scalar.yaml", "drag:\n  law: wall", "drag: wall", AB_ERR_SCHEMA, "drag",
     "drag: wall"},
};

static void test_bad_designs(void **state) {
  fixture *fx = *state;
  for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
    const bad_case *bc = &bad_cases[i];
    char path[512];
    snprintf(path, sizeof path, "%s/%s", fx->dir, bc->file);
    char *text = variant(bc->find, bc->repl);
    write_file(path, text);
    int line = line_of(text, bc->at_line);
    assert_true(line > 0);
    ab_design *d = (ab_design *)&d; /* must come back NULL */
    ab_ctx_clear(fx->ctx);
    int rc = ab_design_load(fx->ctx, path, &d);
    print_message("%s -> %d %s\n", bc->file, rc, ab_ctx_errmsg(fx->ctx));
    assert_int_equal(rc, bc->code);
    assert_int_equal(ab_ctx_errcode(fx->ctx), bc->code);
    assert_null(d);
    assert_names(ab_ctx_errmsg(fx->ctx), path, line, bc->key);
    free(text);
    unlink(path);
  }
}

static void test_missing_file(void **state) {
  fixture *fx = *state;
  char path[512];
  snprintf(path, sizeof path, "%s/no-such-design.yaml", fx->dir);
  ab_design *d = NULL;
  assert_int_equal(ab_design_load(fx->ctx, path, &d), AB_ERR_IO);
  assert_null(d);
  assert_names(ab_ctx_errmsg(fx->ctx), path, 0, NULL);
  assert_non_null(strstr(ab_ctx_errmsg(fx->ctx), "No such file"));
}

/* The committed examples for the CLI tests fail as their names say. */
static void test_committed_bad_designs(void **state) {
  fixture *fx = *state;
  static const struct {
    const char *file, *key, *at_line;
    int code;
  } cases[] = {
      {"unknown-key.yaml", "fluid.viscosity", "  viscosity: 0.65", AB_ERR_SCHEMA},
      {"bad-type.yaml", "rotor.mass_kg", "  mass_kg: heavy", AB_ERR_SCHEMA},
      {"fluid-denser-than-ball.yaml", "fluid.density_kg_m3", "  density_kg_m3: 8000",
       AB_ERR_UNPHYSICAL},
      {"negative-mass.yaml", "ball.mass_g", "  mass_g: -7.6", AB_ERR_UNPHYSICAL},
      {"missing-key.yaml", "ball.track_radius_mm", "ball:", AB_ERR_SCHEMA},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char path[512];
    snprintf(path, sizeof path, "%s/tests/data/bad-designs/%s", source_dir(), cases[i].file);
    char *text = read_text(path);
    int line = line_of(text, cases[i].at_line);
    assert_true(line > 0);
    ab_design *d = NULL;
    assert_int_equal(ab_design_load(fx->ctx, path, &d), cases[i].code);
    assert_null(d);
    assert_names(ab_ctx_errmsg(fx->ctx), path, line, cases[i].key);
    free(text);
  }
}

static void test_set_assignment(void **state) {
  fixture *fx = *state;
  char path[512];
  snprintf(path, sizeof path, "%s/base.yaml", fx->dir);
  write_file(path, base_design);
  ab_design *d = NULL;
  int rc = ab_design_load(fx->ctx, path, &d);
  if (rc) fail_msg("%s", ab_ctx_errmsg(fx->ctx));
  unlink(path);

  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "fluid.density_kg_m3=800"), AB_OK);
  assert_true(d->value[AB_KEY_FLUID_DENSITY] == 800);
  assert_int_equal(d->line[AB_KEY_FLUID_DENSITY], -1);
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, " drag.law = morrison "), AB_OK);
  assert_true(d->value[AB_KEY_DRAG_LAW] == AB_DRAG_MORRISON);
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "virtual_mass.enabled=yes"), AB_OK);
  assert_true(d->value[AB_KEY_VM_ON] == 1);
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "ball.count=2"), AB_OK);
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "balls.1.start_psi_rad=3"), AB_OK);
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "name=a=b"), AB_OK);
  assert_string_equal(d->text[AB_KEY_NAME], "a=b");
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "solver.max_steps=1e5"), AB_OK);
  assert_int_equal(ab_design_validate(fx->ctx, d), AB_OK);

  static const struct {
    const char *assignment, *key;
    int code;
  } bad[] = {
      {"rotor.mass_kg", NULL, AB_ERR_ARG},
      {"=3", NULL, AB_ERR_ARG},
      {"rotor.mas_kg=3", "rotor.mass_kg", AB_ERR_SCHEMA}, /* the suggestion */
      {"rotor.mass_kg=-1", "rotor.mass_kg", AB_ERR_UNPHYSICAL},
      {"rotor.mass_kg=abc", "rotor.mass_kg", AB_ERR_SCHEMA},
      {"rotor.mass_kg=", "rotor.mass_kg", AB_ERR_SCHEMA},
      {"rotor.mass_kg=nan", "rotor.mass_kg", AB_ERR_SCHEMA},
      {"drag.law=fast", "drag.law", AB_ERR_SCHEMA},
      {"virtual_mass.enabled=maybe", "virtual_mass.enabled", AB_ERR_SCHEMA},
      {"ball.count=1.5", "ball.count", AB_ERR_SCHEMA},
      {"ball.count=9", "ball.count", AB_ERR_UNPHYSICAL},
      {"balls.8.mass_g=1", "balls.8.mass_g", AB_ERR_SCHEMA},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double before = d->value[AB_KEY_ROTOR_MASS];
    rc = ab_design_set_assignment(fx->ctx, d, bad[i].assignment);
    print_message("%s -> %d %s\n", bad[i].assignment, rc, ab_ctx_errmsg(fx->ctx));
    assert_int_equal(rc, bad[i].code);
    char want[256];
    snprintf(want, sizeof want, "--set %s", bad[i].assignment);
    assert_non_null(strstr(ab_ctx_errmsg(fx->ctx), want));
    if (bad[i].key) {
      snprintf(want, sizeof want, "'%s'", bad[i].key);
      assert_non_null(strstr(ab_ctx_errmsg(fx->ctx), want));
    }
    assert_true(d->value[AB_KEY_ROTOR_MASS] == before); /* refused = unchanged */
  }

  /* cross-key checks after --set name the assignment */
  assert_int_equal(ab_design_set_assignment(fx->ctx, d, "fluid.density_kg_m3=8000"), AB_OK);
  assert_int_equal(ab_design_validate(fx->ctx, d), AB_ERR_UNPHYSICAL);
  assert_non_null(strstr(ab_ctx_errmsg(fx->ctx), "--set fluid.density_kg_m3=8000"));
  assert_non_null(strstr(ab_ctx_errmsg(fx->ctx), "'fluid.density_kg_m3'"));

  double v = 0;
  assert_int_equal(ab_design_set_number(fx->ctx, d, "fluid.density_kg_m3", 900), AB_OK);
  assert_int_equal(ab_design_get_number(fx->ctx, d, "fluid.density_kg_m3", &v), AB_OK);
  assert_true(v == 900);
  assert_int_equal(ab_design_set_number(fx->ctx, d, "fluid.density_kg_m3", -1), AB_ERR_UNPHYSICAL);
  assert_int_equal(ab_design_set_number(fx->ctx, d, "drag.law", 7), AB_ERR_SCHEMA);
  assert_int_equal(ab_design_set_number(fx->ctx, d, "name", 1), AB_ERR_SCHEMA);
  assert_int_equal(ab_design_get_number(fx->ctx, d, "name", &v), AB_ERR_ARG);
  assert_int_equal(ab_design_get_number(fx->ctx, d, "no.such", &v), AB_ERR_SCHEMA);
  assert_int_equal(ab_design_set_number(fx->ctx, d, "rotor.stiffness_n_m", NAN), AB_OK);
  ab_design_destroy(d);
}

static void test_schema(void **state) {
  (void)state;
  assert_int_equal(ab_schema_count(), AB_N_KEYS);
  char buf[64];
  for (int i = 0; i < AB_N_KEYS; i++) {
    const char *name = ab_schema_name(i);
    assert_non_null(name);
    assert_int_equal(des_key_id(name), i); /* also: names are unique */
    const char *doc = ab_schema_doc(i);
    if (!doc || !*doc) fail_msg("key '%s' has no doc", name);
    assert_non_null(ab_schema_type(i));
    assert_non_null(ab_schema_default(i, buf, sizeof buf));
    const ab_key_info *k = &ab_keys[i];
    if (k->flags & AB_KF_REQ) assert_true(isnan(k->def));
    if ((k->type == AB_T_NUM || k->type == AB_T_INT) && !isnan(k->def)) {
      if (!(k->def >= k->lo && k->def <= k->hi)) fail_msg("default of '%s' out of its range", name);
    }
  }
  assert_null(ab_schema_name(AB_N_KEYS));
  assert_null(ab_schema_doc(-1));
  assert_string_equal(ab_keys[AB_KEY_BALL_FIELD(0, 0)].name, "balls.0.mass_g");
  assert_string_equal(ab_keys[AB_KEY_BALL_FIELD(7, 4)].name, "balls.7.race");
  assert_int_equal(ab_keys[AB_KEY_BALL7_RACE].type, AB_T_INT);
  assert_string_equal(ab_schema_default(AB_KEY_DRAG_LAW, buf, sizeof buf), "wall");
  assert_string_equal(ab_schema_default(AB_KEY_ROTOR_MASS, buf, sizeof buf), "(required)");
  assert_string_equal(ab_schema_default(AB_KEY_SEARCH_MAX_RESIDUAL, buf, sizeof buf), ".inf");
  assert_string_equal(ab_schema_type(AB_KEY_VM_ON), "bool");

  /* a fresh design holds the defaults and misses the required keys */
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  assert_int_equal(ab_design_create(ctx, &d), AB_OK);
  assert_true(d->value[AB_KEY_FRICTION_MU] == 1.5e-4);
  assert_true(isnan(d->value[AB_KEY_ROTOR_MASS]));
  assert_string_equal(ab_design_path(d), "");
  assert_int_equal(ab_design_validate(ctx, d), AB_ERR_SCHEMA);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "'rotor.mass_kg'"));
  ab_design_destroy(d);
  ab_design_destroy(NULL);
  ab_ctx_destroy(ctx);
}

static void test_enum_round_trip(void **state) {
  (void)state;
  int n_enum_keys = 0;
  for (int i = 0; i < AB_N_KEYS; i++) {
    if (ab_keys[i].type != AB_T_ENUM) continue;
    n_enum_keys++;
    int n = 0;
    for (int code = 0; des_enum_text(i, code); code++, n++)
      assert_int_equal(des_enum_code(i, des_enum_text(i, code)), code);
    assert_true(n >= 2);
    assert_non_null(des_enum_text(i, (int)ab_keys[i].def));
    assert_int_equal(des_enum_code(i, "no-such-value"), -1);
  }
  assert_int_equal(n_enum_keys, 3); /* drag.law, friction.model, correction.family */
  assert_int_equal(des_enum_code(AB_KEY_FRICTION_MODEL, "static_rolling"),
                   AB_FRICTION_STATIC_ROLLING);
  assert_string_equal(des_enum_text(AB_KEY_DRAG_LAW, AB_DRAG_TABLE), "table");
  assert_null(des_enum_text(AB_KEY_DRAG_LAW, 99));
  assert_int_equal(des_enum_code(AB_KEY_ROTOR_MASS, "wall"), -1); /* not an ENUM key */
}

/* The range a fit may give one key with the design staying valid: the
 * ball no lighter than the fluid it displaces (rho_fl V, computed here),
 * the fluid no denser than the ball (its density key or its mass over its
 * volume); the limits are valid designs. */
static void test_key_limits(void **state) {
  fixture *fx = *state;
  char path[512];
  snprintf(path, sizeof path, "%s/designs/lab-centrifuge.yaml", source_dir());
  ab_design *d = NULL;
  assert_int_equal(ab_design_load(fx->ctx, path, &d), AB_OK);
  double vol_m3 = M_PI / 6 * pow(12.27e-3, 3), lo = 0, hi = 1e9;
  des_key_limits(d, AB_KEY_BALL_MASS, &lo, &hi);
  printf("ball.mass_g above %.6g g (760 kg/m^3 x %.6g m^3)\n", lo, vol_m3);
  assert_true(fabs(lo / (1e3 * 760 * vol_m3) - 1) < 1e-5);
  assert_true(hi == 1e9);
  lo = 0, hi = 1e9;
  des_key_limits(d, AB_KEY_FLUID_DENSITY, &lo, &hi);
  assert_true(fabs(hi / fmin(7850, 7.6e-3 / vol_m3) - 1) < 1e-5); /* ball.density_kg_m3 or m_b / V */
  lo = 0, hi = 1e9;
  des_key_limits(d, AB_KEY_BALL_DIAMETER, &lo, &hi);
  assert_true(fabs(pow(hi * 1e-3, 3) * M_PI / 6 * 760 / 7.6e-3 - 1) < 1e-5);
  lo = 0, hi = 1e9;
  des_key_limits(d, AB_KEY_ROTOR_MASS, &lo, &hi); /* no rule: unchanged */
  assert_true(lo == 0 && hi == 1e9);
  assert_int_equal(ab_design_set_number(fx->ctx, d, "ball.mass_g", 1.001 * 1e3 * 760 * vol_m3), AB_OK);
  assert_int_equal(ab_design_validate(fx->ctx, d), AB_OK);
  assert_int_equal(ab_design_set_number(fx->ctx, d, "ball.mass_g", 0.999 * 1e3 * 760 * vol_m3), AB_OK);
  assert_int_not_equal(ab_design_validate(fx->ctx, d), AB_OK);
  ab_design_destroy(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reference_design), cmocka_unit_test(test_bad_designs),
      cmocka_unit_test(test_missing_file),     cmocka_unit_test(test_committed_bad_designs),
      cmocka_unit_test(test_set_assignment),   cmocka_unit_test(test_schema),
      cmocka_unit_test(test_enum_round_trip),  cmocka_unit_test(test_key_limits),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
