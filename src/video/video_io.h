/* video_io.h -- frames in and out of video files with FFmpeg's libraries.
 *
 * The writer encodes 32-bit native-endian ARGB frames (cairo's
 * CAIRO_FORMAT_ARGB32 / RGB24 layout) as FFV1 (lossless) or H.264 (libx264)
 * in whatever container the file name asks for (.mkv, .mp4, .nut, ...). It
 * writes to a hidden temporary beside the target and renames it only when the
 * trailer is written, so a failed render never leaves half a video.
 *
 * The reader decodes the first video stream and hands out the luminance of
 * each frame (8-bit, the Y plane of planar YUV directly, anything else via
 * libswscale) with its presentation time in seconds, in presentation order.
 * Every error names the file, and the frame where there is one.
 */
#ifndef AB_VIDEO_IO_H
#define AB_VIDEO_IO_H

#include <stddef.h>
#include <stdint.h>

#include "autobal.h"

/* ---- writing ---------------------------------------------------------- */

typedef enum vid_codec { VID_FFV1, VID_H264 } vid_codec;

typedef struct vid_writer_opts {
  int width, height;     /* pixels, both even */
  double fps;            /* nominal frame rate, written to the stream */
  vid_codec codec;
  int crf;               /* H.264 constant rate factor (0 = lossless; default 18) */
  size_t n_meta;         /* container tags */
  const char *const *meta_keys;
  const char *const *meta_values;
} vid_writer_opts;

typedef struct vid_writer vid_writer;

/* Open PATH for writing; the container comes from its extension. */
int vid_writer_open(ab_ctx *ctx, const char *path, const vid_writer_opts *o, vid_writer **out);
/* Encode one frame of width x height ARGB32 pixels (stride in bytes) shown at
 * t_s seconds; times must increase. */
int vid_writer_put(vid_writer *w, const uint8_t *argb, int stride, double t_s);
/* Flush the encoder, write the trailer and rename the file into place. */
int vid_writer_finish(vid_writer *w);
/* Free; an unfinished file's temporary is removed. NULL-safe. */
void vid_writer_destroy(vid_writer *w);
/* 1 if this libavcodec can encode codec c. */
int vid_codec_available(vid_codec c);

/* ---- reading ---------------------------------------------------------- */

typedef struct vid_reader vid_reader;

typedef struct vid_frame {
  const uint8_t *luma; /* width x height, 8-bit, owned by the reader */
  int stride;          /* bytes per row */
  double t_s;          /* presentation time from the stream's start, s */
  long index;          /* 0-based frame number */
} vid_frame;

/* Open PATH and its decoder with `threads` threads (0 = FFmpeg's choice). */
int vid_reader_open(ab_ctx *ctx, const char *path, int threads, vid_reader **out);
int vid_reader_width(const vid_reader *r);
int vid_reader_height(const vid_reader *r);
/* Average frame rate the container states (0 if unknown). */
double vid_reader_fps(const vid_reader *r);
/* Duration the container states, s (0 if unknown). */
double vid_reader_duration(const vid_reader *r);
/* Name of the codec ("ffv1", "h264", ...). */
const char *vid_reader_codec(const vid_reader *r);
/* Next frame: 1 and *f filled, 0 at the end of the stream, or an error code
 * (a damaged or truncated stream) naming file and frame. f stays valid until
 * the next call. */
int vid_reader_next(vid_reader *r, vid_frame *f);
void vid_reader_destroy(vid_reader *r);

/* Silence FFmpeg's own log on stderr. Process-wide, so only a program (the
 * CLI) calls it; the library reports through ab_ctx alone. */
void vid_quiet_ffmpeg(void);

#endif
