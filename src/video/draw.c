/* draw.c -- one instant of the rig from above: a light table, the dark rotor
 * disc (its rim is what the tracker fits), the lighter race channel holding
 * the fluid, the balls as shaded steel spheres and a white dot marking the
 * unbalance. Greys differ enough that a tracker can tell each part apart by
 * brightness alone, as a lit rig with a dark rotor gives.
 */
#include "draw.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>

#include "core/ctx.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Greys, 0..1. */
static const double table_grey = 0.78, disc_grey = 0.16, race_grey = 0.34, wall_grey = 0.08,
                    marker_grey = 0.97, occluder_grey = 0.05;

static double design_number(const ab_design *d, const char *key) {
  double v = NAN;
  ab_design_get_number(NULL, d, key, &v);
  return v;
}

/* Ball diameter: given, or from mass and density. */
static double ball_diameter_m(const ab_design *d) {
  double dmm = design_number(d, "ball.diameter_mm");
  if (isfinite(dmm)) return dmm * 1e-3;
  double m = design_number(d, "ball.mass_g") * 1e-3, rho = design_number(d, "ball.density_kg_m3");
  return cbrt(6.0 * m / (M_PI * rho));
}

/* The renderer draws one race of equal balls: refuse designs it would draw wrong. */
static int check_one_race(ab_ctx *ctx, const ab_design *d, int n) {
  if (design_number(d, "ball.races") != 1)
    return ab_fail(ctx, AB_ERR_UNSUPPORTED, "render draws one race; the design has ball.races = %g",
                   design_number(d, "ball.races"));
  static const char *const per_ball[] = {"track_radius_mm", "diameter_mm", "mass_g"};
  for (int k = 0; k < n; k++)
    for (size_t j = 0; j < sizeof per_ball / sizeof per_ball[0]; j++) {
      char key[64];
      snprintf(key, sizeof key, "balls.%d.%s", k, per_ball[j]);
      if (isfinite(design_number(d, key)))
        return ab_fail(ctx, AB_ERR_UNSUPPORTED, "render draws equal balls; the design sets %s", key);
    }
  return AB_OK;
}

int vid_scene_from_design(ab_ctx *ctx, const ab_design *d, int width, int height, vid_scene *s) {
  int n = (int)design_number(d, "ball.count");
  int status = check_one_race(ctx, d, n);
  if (status) return status;
  double race_m = design_number(d, "ball.track_radius_mm") * 1e-3, ball_m = ball_diameter_m(d);
  double disc_m = race_m + 1.6 * ball_m;
  double side = width < height ? width : height;
  *s = (vid_scene){.width = width, .height = height, .cx = 0.5 * width, .cy = 0.5 * height,
                   .n_balls = n, .occluder_rad = NAN};
  s->px_per_m = 0.45 * side / disc_m;
  s->disc_r_px = disc_m * s->px_per_m;
  s->race_r_px = race_m * s->px_per_m;
  s->ball_d_px = ball_m * s->px_per_m;
  s->race_half_px = 0.65 * s->ball_d_px;
  s->marker_r_px = 0.55 * s->race_r_px;
  s->marker_d_px = 0.6 * s->ball_d_px;
  s->occluder_w_px = 1.5 * s->ball_d_px;
  if (s->ball_d_px < 4)
    return ab_fail(ctx, AB_ERR_ARG, "a %dx%d image draws the ball %.1f px wide; need >= 4 px", width,
                   height, s->ball_d_px);
  return AB_OK;
}

static void circle(cairo_t *cr, double x, double y, double r, double grey) {
  cairo_set_source_rgb(cr, grey, grey, grey);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  cairo_fill(cr);
}

/* A steel ball lit from above: bright centre, darker rim. */
static void ball(cairo_t *cr, double x, double y, double r) {
  cairo_pattern_t *p = cairo_pattern_create_radial(x, y, 0, x, y, r);
  cairo_pattern_add_color_stop_rgb(p, 0.0, 0.96, 0.96, 0.96);
  cairo_pattern_add_color_stop_rgb(p, 0.7, 0.80, 0.80, 0.82);
  cairo_pattern_add_color_stop_rgb(p, 1.0, 0.55, 0.55, 0.57);
  cairo_set_source(cr, p);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_pattern_destroy(p);
}

/* The occluder: a bar from beyond the image edge to inside the race, fixed
 * to the camera (a cable, a bracket). */
static void occluder(cairo_t *cr, const vid_scene *s) {
  double c = cos(s->occluder_rad), sn = -sin(s->occluder_rad);
  double r0 = s->race_r_px - s->race_half_px - 0.3 * s->ball_d_px, r1 = s->width + s->height;
  double hx = -sn * 0.5 * s->occluder_w_px, hy = c * 0.5 * s->occluder_w_px;
  cairo_set_source_rgb(cr, occluder_grey, occluder_grey, occluder_grey);
  cairo_move_to(cr, s->cx + r0 * c + hx, s->cy + r0 * sn + hy);
  cairo_line_to(cr, s->cx + r1 * c + hx, s->cy + r1 * sn + hy);
  cairo_line_to(cr, s->cx + r1 * c - hx, s->cy + r1 * sn - hy);
  cairo_line_to(cr, s->cx + r0 * c - hx, s->cy + r0 * sn - hy);
  cairo_close_path(cr);
  cairo_fill(cr);
}

typedef void (*layer_fn)(cairo_t *cr, const vid_scene *s, const vid_pose *p);

static void base_layer(cairo_t *cr, const vid_scene *s, const vid_pose *p) {
  cairo_set_source_rgb(cr, table_grey, table_grey, table_grey);
  cairo_paint(cr);
  double x = s->cx + p->x_m * s->px_per_m, y = s->cy - p->y_m * s->px_per_m;
  circle(cr, x, y, s->disc_r_px, disc_grey);
  circle(cr, x, y, s->race_r_px + s->race_half_px + 1.5, wall_grey);
  circle(cr, x, y, s->race_r_px + s->race_half_px, race_grey);
  circle(cr, x, y, s->race_r_px - s->race_half_px, wall_grey);
  circle(cr, x, y, s->race_r_px - s->race_half_px - 1.5, disc_grey);
}

static void moving_layer(cairo_t *cr, const vid_scene *s, const vid_pose *p) {
  double x = s->cx + p->x_m * s->px_per_m, y = s->cy - p->y_m * s->px_per_m;
  circle(cr, x + s->marker_r_px * cos(p->rotor_rad), y - s->marker_r_px * sin(p->rotor_rad),
         0.5 * s->marker_d_px, marker_grey);
  for (int k = 0; k < s->n_balls; k++)
    ball(cr, x + s->race_r_px * cos(p->ball_rad[k]), y - s->race_r_px * sin(p->ball_rad[k]),
         0.5 * s->ball_d_px);
  if (isfinite(s->occluder_rad)) occluder(cr, s);
}

static void both_layers(cairo_t *cr, const vid_scene *s, const vid_pose *p) {
  base_layer(cr, s, p);
  moving_layer(cr, s, p);
}

static int draw(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride,
                layer_fn layer) {
  cairo_surface_t *surf = cairo_image_surface_create_for_data(argb, CAIRO_FORMAT_RGB24, s->width,
                                                              s->height, stride);
  cairo_t *cr = cairo_create(surf);
  int status = AB_OK;
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    status = ab_fail(ctx, AB_ERR_NOMEM, "cairo: %s", cairo_status_to_string(cairo_status(cr)));
  else {
    layer(cr, s, p);
    cairo_surface_flush(surf);
  }
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  return status;
}

int vid_draw_pose(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride) {
  return draw(ctx, s, p, argb, stride, both_layers);
}

int vid_draw_base(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride) {
  return draw(ctx, s, p, argb, stride, base_layer);
}

int vid_draw_moving(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride) {
  return draw(ctx, s, p, argb, stride, moving_layer);
}
