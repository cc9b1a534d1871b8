/* debug_png.c -- an annotated PNG of one tracked frame (cairo). Green: the
 * fitted rim; blue: the race circle; cyan: the marker circle; red: the
 * marker found, with a spoke from the centre; yellow: each ball found, with
 * its number; a found-nothing object is listed as "not found" in the caption.
 */
#include "debug_png.h"

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/atomic_file.h"
#include "core/ctx.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static cairo_status_t to_buf(void *closure, const unsigned char *data, unsigned int len) {
  return ab_buf_append(closure, (const char *)data, len) ? CAIRO_STATUS_NO_MEMORY : CAIRO_STATUS_SUCCESS;
}

static void ring(cairo_t *cr, const vid_circle *c, double r, double red, double green, double blue) {
  cairo_set_source_rgba(cr, red, green, blue, 0.8);
  cairo_set_line_width(cr, 1.0);
  cairo_arc(cr, c->cx, c->cy, r, 0, 2 * M_PI);
  cairo_stroke(cr);
}

static void caption(cairo_t *cr, const vid_debug_info *d, int height) {
  char line[256];
  double size = height < 300 ? 9 : 12;
  cairo_select_font_face(cr, "monospace", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_set_source_rgb(cr, 1, 0.2, 0.2);
  snprintf(line, sizeof line, "frame %ld  t = %.3f s", d->frame, d->t_s);
  cairo_move_to(cr, 4, size + 2);
  cairo_show_text(cr, line);
  if (isnan(d->rotor_rad)) snprintf(line, sizeof line, "marker: not found");
  else snprintf(line, sizeof line, "marker %.3f rad", remainder(d->rotor_rad, 2 * M_PI));
  cairo_move_to(cr, 4, 2 * size + 4);
  cairo_show_text(cr, line);
  for (int k = 0; k < d->n_balls; k++) {
    if (isnan(d->ball_rad[k])) snprintf(line, sizeof line, "ball %d: not found", k);
    else snprintf(line, sizeof line, "ball %d %.3f rad", k, remainder(d->ball_rad[k], 2 * M_PI));
    cairo_move_to(cr, 4, (k + 3) * (size + 2) + 2);
    cairo_show_text(cr, line);
  }
}

static void marks(cairo_t *cr, const vid_debug_info *d) {
  const vid_circle *c = &d->rim;
  if (!isnan(d->rotor_rad)) {
    double x = c->cx + d->marker_r_px * cos(d->rotor_rad), y = c->cy - d->marker_r_px * sin(d->rotor_rad);
    cairo_set_source_rgb(cr, 1, 0.1, 0.1);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, c->cx, c->cy);
    cairo_line_to(cr, x, y);
    cairo_stroke(cr);
    cairo_arc(cr, x, y, 3, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  for (int k = 0; k < d->n_balls; k++) {
    if (isnan(d->ball_rad[k])) continue;
    double x = c->cx + d->race_r_px * cos(d->ball_rad[k]), y = c->cy - d->race_r_px * sin(d->ball_rad[k]);
    cairo_set_source_rgb(cr, 1, 0.9, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_arc(cr, x, y, 0.5 * d->ball_d_px + 2, 0, 2 * M_PI);
    cairo_stroke(cr);
    cairo_move_to(cr, x - 1.5, y);
    cairo_line_to(cr, x + 1.5, y);
    cairo_move_to(cr, x, y - 1.5);
    cairo_line_to(cr, x, y + 1.5);
    cairo_stroke(cr);
    char label[16];
    snprintf(label, sizeof label, "%d", k);
    cairo_move_to(cr, x + 0.5 * d->ball_d_px + 3, y - 0.5 * d->ball_d_px - 3);
    cairo_show_text(cr, label);
  }
}

int vid_debug_png(ab_ctx *ctx, const char *dir, const vid_image *im, const vid_debug_info *d) {
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, im->w, im->h);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return ab_fail(ctx, AB_ERR_NOMEM, "debug frame %ld", d->frame);
  }
  unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < im->h; y++)
    for (int x = 0; x < im->w; x++) {
      uint32_t g = im->p[(size_t)y * (size_t)im->stride + x];
      ((uint32_t *)(px + (size_t)y * (size_t)stride))[x] = 0xff000000u | g << 16 | g << 8 | g;
    }
  cairo_surface_mark_dirty(s);
  cairo_t *cr = cairo_create(s);
  ring(cr, &d->rim, d->rim.r, 0.1, 0.9, 0.1);
  ring(cr, &d->rim, d->race_r_px, 0.2, 0.4, 1.0);
  ring(cr, &d->rim, d->marker_r_px, 0.1, 0.8, 0.9);
  marks(cr, d);
  caption(cr, d, im->h);
  cairo_destroy(cr);
  ab_buf b = {0};
  int status = cairo_surface_write_to_png_stream(s, to_buf, &b) == CAIRO_STATUS_SUCCESS
                   ? AB_OK
                   : ab_fail(ctx, AB_ERR_NOMEM, "debug frame %ld: PNG", d->frame);
  cairo_surface_destroy(s);
  if (!status) {
    char path[4096];
    snprintf(path, sizeof path, "%s/frame-%06ld.png", dir, d->frame);
    status = ab_file_write_atomic(ctx, path, b.p, b.len);
  }
  ab_buf_free(&b);
  return status;
}

void vid_debug_release_fonts(void) {
  cairo_debug_reset_static_data();
  FcFini();
}
