/* video_io.c -- encode and decode with libavformat, libavcodec, libswscale.
 *
 * Writer: ARGB32 -> (swscale) yuv420p -> FFV1 (level 3, slice CRCs, so a
 * damaged file is detected on reading) or libx264 -> muxer chosen by the
 * file name, into a temporary that is renamed over the target on success.
 * Reader: demux the best video stream, decode in presentation order, give
 * the Y plane (or a GRAY8 conversion) and the time from the stream start.
 * A stream that stops short of the duration its container states is
 * reported as truncated rather than silently shorter.
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fsync */

#include "video_io.h"

#include <errno.h>
#include <fcntl.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "core/ctx.h"

/* Encoder clock: 90 kHz, the MPEG convention, fine enough for any frame rate. */
static const AVRational enc_time_base = {1, 90000};

static const char *averr(int code, char *buf, size_t n) {
  av_strerror(code, buf, n);
  return buf;
}

static int fail_av(ab_ctx *ctx, int status, const char *path, const char *what, int code) {
  char msg[AV_ERROR_MAX_STRING_SIZE];
  return ab_fail(ctx, status, "%s: %s (%s)", path, what, averr(code, msg, sizeof msg));
}

void vid_quiet_ffmpeg(void) { av_log_set_level(AV_LOG_QUIET); }

/* ---- writer ------------------------------------------------------------- */

struct vid_writer {
  ab_ctx *ctx;
  char *path, *tmp;
  AVFormatContext *fmt;
  AVCodecContext *enc;
  AVStream *st;
  AVFrame *frame;
  AVPacket *pkt;
  struct SwsContext *sws;
  int64_t last_pts;
  int finished;
};

static const char *const codec_names[] = {[VID_FFV1] = "ffv1", [VID_H264] = "libx264"};

int vid_codec_available(vid_codec c) {
  return avcodec_find_encoder_by_name(codec_names[c]) != NULL;
}

/* "DIR/.BASE.XXXXXX", created empty so the name is ours. */
static int make_temp(ab_ctx *ctx, vid_writer *w) {
  struct stat st;
  if (lstat(w->path, &st) == 0 && !S_ISREG(st.st_mode))
    return ab_fail(ctx, AB_ERR_IO, "%s: not a regular file; refusing to replace it", w->path);
  const char *slash = strrchr(w->path, '/');
  size_t dirlen = slash ? (size_t)(slash - w->path) + 1 : 0;
  size_t n = strlen(w->path) + 10;
  if (!(w->tmp = malloc(n))) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", w->path);
  snprintf(w->tmp, n, "%.*s.%s.XXXXXX", (int)dirlen, w->path, w->path + dirlen);
  int fd = mkstemp(w->tmp);
  if (fd < 0) {
    int err = errno;
    free(w->tmp);
    w->tmp = NULL;
    return ab_fail_io(ctx, w->path, err);
  }
  fchmod(fd, 0644);
  close(fd);
  return AB_OK;
}

static int open_encoder(vid_writer *w, const vid_writer_opts *o) {
  const AVCodec *codec = avcodec_find_encoder_by_name(codec_names[o->codec]);
  if (!codec)
    return ab_fail(w->ctx, AB_ERR_UNSUPPORTED, "%s: this FFmpeg has no %s encoder", w->path,
                   codec_names[o->codec]);
  if (!(w->enc = avcodec_alloc_context3(codec))) return ab_fail(w->ctx, AB_ERR_NOMEM, "encoder");
  w->enc->width = o->width;
  w->enc->height = o->height;
  w->enc->pix_fmt = AV_PIX_FMT_YUV420P;
  w->enc->time_base = enc_time_base;
  w->enc->framerate = av_d2q(o->fps, 100000);
  w->enc->gop_size = (int)ceil(o->fps); /* a key frame a second: seekable, robust */
  if (w->fmt->oformat->flags & AVFMT_GLOBALHEADER) w->enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary *opt = NULL;
  if (o->codec == VID_FFV1) {
    av_dict_set(&opt, "level", "3", 0);
    av_dict_set(&opt, "slicecrc", "1", 0);
  } else {
    av_dict_set_int(&opt, "crf", o->crf, 0);
    av_dict_set(&opt, "preset", "fast", 0);
  }
  int rc = avcodec_open2(w->enc, codec, &opt);
  av_dict_free(&opt);
  if (rc < 0) return fail_av(w->ctx, AB_ERR_UNSUPPORTED, w->path, "cannot open the encoder", rc);
  return AB_OK;
}

static int open_output(vid_writer *w, const vid_writer_opts *o) {
  const AVOutputFormat *of = av_guess_format(NULL, w->path, NULL);
  if (!of)
    return ab_fail(w->ctx, AB_ERR_ARG, "%s: no container for this file name (use .mkv, .mp4, .nut)",
                   w->path);
  int rc = avformat_alloc_output_context2(&w->fmt, of, NULL, w->tmp);
  if (rc < 0) return fail_av(w->ctx, AB_ERR_NOMEM, w->path, "output", rc);
  int status = open_encoder(w, o);
  if (status) return status;
  if (!(w->st = avformat_new_stream(w->fmt, NULL))) return ab_fail(w->ctx, AB_ERR_NOMEM, "stream");
  w->st->time_base = enc_time_base;
  w->st->avg_frame_rate = w->enc->framerate;
  avcodec_parameters_from_context(w->st->codecpar, w->enc);
  for (size_t i = 0; i < o->n_meta; i++) av_dict_set(&w->fmt->metadata, o->meta_keys[i], o->meta_values[i], 0);
  if ((rc = avio_open(&w->fmt->pb, w->tmp, AVIO_FLAG_WRITE)) < 0)
    return fail_av(w->ctx, AB_ERR_IO, w->path, "cannot open for writing", rc);
  if ((rc = avformat_write_header(w->fmt, NULL)) < 0) {
    char what[160];
    snprintf(what, sizeof what, "the %s container cannot hold %s video (FFV1 goes in .mkv or .nut)",
             of->name, w->enc->codec->name);
    return fail_av(w->ctx, AB_ERR_UNSUPPORTED, w->path, what, rc);
  }
  return AB_OK;
}

int vid_writer_open(ab_ctx *ctx, const char *path, const vid_writer_opts *o, vid_writer **out) {
  *out = NULL;
  if (!path || !o || o->width < 16 || o->height < 16 || (o->width | o->height) & 1 || !(o->fps > 0))
    return ab_fail(ctx, AB_ERR_ARG, "%s: video needs an even size of at least 16x16 and fps > 0",
                   path ? path : "video");
  vid_writer *w = calloc(1, sizeof *w);
  if (!w || !(w->path = strdup(path))) {
    free(w);
    return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  }
  w->ctx = ctx;
  w->last_pts = INT64_MIN;
  int status = make_temp(ctx, w);
  if (!status) status = open_output(w, o);
  if (!status) {
    w->frame = av_frame_alloc();
    w->pkt = av_packet_alloc();
    w->sws = sws_getContext(o->width, o->height, AV_PIX_FMT_RGB32, o->width, o->height,
                            AV_PIX_FMT_YUV420P, SWS_BILINEAR, NULL, NULL, NULL);
    if (!w->frame || !w->pkt || !w->sws) status = ab_fail(ctx, AB_ERR_NOMEM, "%s: encoder buffers", path);
  }
  if (!status) {
    w->frame->format = AV_PIX_FMT_YUV420P;
    w->frame->width = o->width;
    w->frame->height = o->height;
    if (av_frame_get_buffer(w->frame, 0) < 0) status = ab_fail(ctx, AB_ERR_NOMEM, "%s: frame", path);
  }
  if (status) {
    vid_writer_destroy(w);
    return status;
  }
  *out = w;
  return AB_OK;
}

/* Send one frame (NULL flushes) and write every packet the encoder returns. */
static int encode(vid_writer *w, AVFrame *frame) {
  int rc = avcodec_send_frame(w->enc, frame);
  if (rc < 0) return fail_av(w->ctx, AB_ERR_IO, w->path, "encoder", rc);
  for (;;) {
    rc = avcodec_receive_packet(w->enc, w->pkt);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return AB_OK;
    if (rc < 0) return fail_av(w->ctx, AB_ERR_IO, w->path, "encoder", rc);
    av_packet_rescale_ts(w->pkt, w->enc->time_base, w->st->time_base);
    w->pkt->stream_index = w->st->index;
    rc = av_interleaved_write_frame(w->fmt, w->pkt);
    if (rc < 0) return fail_av(w->ctx, AB_ERR_IO, w->path, "cannot write", rc);
  }
}

int vid_writer_put(vid_writer *w, const uint8_t *argb, int stride, double t_s) {
  int64_t pts = llrint(t_s * enc_time_base.den);
  if (pts <= w->last_pts)
    return ab_fail(w->ctx, AB_ERR_ARG, "%s: frame times must increase (t = %.6f s)", w->path, t_s);
  if (av_frame_make_writable(w->frame) < 0) return ab_fail(w->ctx, AB_ERR_NOMEM, "%s: frame", w->path);
  const uint8_t *src[1] = {argb};
  int src_stride[1] = {stride};
  sws_scale(w->sws, src, src_stride, 0, w->enc->height, w->frame->data, w->frame->linesize);
  w->frame->pts = pts;
  w->last_pts = pts;
  return encode(w, w->frame);
}

int vid_writer_finish(vid_writer *w) {
  int status = encode(w, NULL);
  int rc;
  if (!status && (rc = av_write_trailer(w->fmt)) < 0)
    status = fail_av(w->ctx, AB_ERR_IO, w->path, "cannot write the trailer", rc);
  if (!status && (rc = avio_closep(&w->fmt->pb)) < 0)
    status = fail_av(w->ctx, AB_ERR_IO, w->path, "cannot close", rc);
  if (!status) { /* on disk before it becomes visible under its name */
    int fd = open(w->tmp, O_RDONLY);
    if (fd >= 0) {
      (void)fsync(fd);
      close(fd);
    }
    if (rename(w->tmp, w->path) != 0) status = ab_fail_io(w->ctx, w->path, errno);
    else w->finished = 1;
  }
  return status;
}

void vid_writer_destroy(vid_writer *w) {
  if (!w) return;
  if (w->fmt) {
    if (w->fmt->pb) avio_closep(&w->fmt->pb);
    avformat_free_context(w->fmt);
  }
  if (w->tmp && !w->finished) unlink(w->tmp);
  avcodec_free_context(&w->enc);
  av_frame_free(&w->frame);
  av_packet_free(&w->pkt);
  sws_freeContext(w->sws);
  free(w->tmp);
  free(w->path);
  free(w);
}

/* ---- reader ------------------------------------------------------------- */

struct vid_reader {
  ab_ctx *ctx;
  char *path;
  AVFormatContext *fmt;
  AVCodecContext *dec;
  int stream;
  AVRational tb;
  int64_t start_pts;
  AVPacket *pkt;
  AVFrame *frame;
  struct SwsContext *sws;
  uint8_t *gray;
  int gray_stride;
  long index;
  int flushing, ended;
  double last_t;
};

static int open_decoder(vid_reader *r, int threads) {
  const AVCodec *codec = NULL;
  int s = av_find_best_stream(r->fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (s < 0) return ab_fail(r->ctx, AB_ERR_PARSE, "%s: not a video (no video stream)", r->path);
  if (!codec)
    return ab_fail(r->ctx, AB_ERR_UNSUPPORTED, "%s: no decoder for its video codec", r->path);
  AVStream *st = r->fmt->streams[s];
  r->stream = s;
  r->tb = st->time_base;
  r->start_pts = st->start_time;
  if (!(r->dec = avcodec_alloc_context3(codec))) return ab_fail(r->ctx, AB_ERR_NOMEM, "decoder");
  avcodec_parameters_to_context(r->dec, st->codecpar);
  r->dec->thread_count = threads;
  /* Checksums on, and damage is an error, not a concealed frame. */
  r->dec->err_recognition = AV_EF_CRCCHECK | AV_EF_BITSTREAM | AV_EF_EXPLODE;
  int rc = avcodec_open2(r->dec, codec, NULL);
  if (rc < 0) return fail_av(r->ctx, AB_ERR_PARSE, r->path, "cannot open the decoder", rc);
  if (r->dec->width < 8 || r->dec->height < 8)
    return ab_fail(r->ctx, AB_ERR_PARSE, "%s: video frames of %dx%d pixels are too small", r->path,
                   r->dec->width, r->dec->height);
  return AB_OK;
}

int vid_reader_open(ab_ctx *ctx, const char *path, int threads, vid_reader **out) {
  *out = NULL;
  vid_reader *r = calloc(1, sizeof *r);
  if (!r || !(r->path = strdup(path))) {
    free(r);
    return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  }
  r->ctx = ctx;
  r->last_t = -INFINITY;
  int status = AB_OK;
  struct stat st;
  if (stat(path, &st) != 0) status = ab_fail_io(ctx, path, errno);
  else if (!S_ISREG(st.st_mode)) status = ab_fail(ctx, AB_ERR_IO, "%s: not a regular file", path);
  else if (st.st_size == 0) status = ab_fail(ctx, AB_ERR_PARSE, "%s: empty file, not a video", path);
  int rc;
  if (!status && (rc = avformat_open_input(&r->fmt, path, NULL, NULL)) < 0)
    status = fail_av(ctx, AB_ERR_PARSE, path, "not a video, or damaged beyond reading", rc);
  if (!status && (rc = avformat_find_stream_info(r->fmt, NULL)) < 0)
    status = fail_av(ctx, AB_ERR_PARSE, path, "cannot read the stream", rc);
  if (!status) status = open_decoder(r, threads);
  if (!status) {
    r->pkt = av_packet_alloc();
    r->frame = av_frame_alloc();
    if (!r->pkt || !r->frame) status = ab_fail(ctx, AB_ERR_NOMEM, "%s: decoder buffers", path);
  }
  if (status) {
    vid_reader_destroy(r);
    return status;
  }
  *out = r;
  return AB_OK;
}

int vid_reader_width(const vid_reader *r) { return r->dec->width; }
int vid_reader_height(const vid_reader *r) { return r->dec->height; }
const char *vid_reader_codec(const vid_reader *r) { return r->dec->codec->name; }

double vid_reader_fps(const vid_reader *r) {
  AVRational q = r->fmt->streams[r->stream]->avg_frame_rate;
  return q.num > 0 && q.den > 0 ? av_q2d(q) : 0;
}

double vid_reader_duration(const vid_reader *r) {
  AVStream *st = r->fmt->streams[r->stream];
  if (st->duration > 0 && st->duration != AV_NOPTS_VALUE) return st->duration * av_q2d(st->time_base);
  if (r->fmt->duration > 0 && r->fmt->duration != AV_NOPTS_VALUE) return r->fmt->duration / (double)AV_TIME_BASE;
  return 0;
}

/* Formats whose first plane is 8-bit luminance, usable as it is. */
static int luma_plane_direct(enum AVPixelFormat f) {
  static const enum AVPixelFormat direct[] = {
      AV_PIX_FMT_YUV420P, AV_PIX_FMT_YUV422P, AV_PIX_FMT_YUV444P, AV_PIX_FMT_YUVJ420P,
      AV_PIX_FMT_YUVJ422P, AV_PIX_FMT_YUVJ444P, AV_PIX_FMT_GRAY8, AV_PIX_FMT_NV12,
      AV_PIX_FMT_YUV410P, AV_PIX_FMT_YUV411P, AV_PIX_FMT_YUV440P, AV_PIX_FMT_YUVA420P};
  for (size_t i = 0; i < sizeof direct / sizeof direct[0]; i++)
    if (direct[i] == f) return 1;
  return 0;
}

static int to_gray(vid_reader *r, vid_frame *f) {
  AVFrame *fr = r->frame;
  if (fr->width != r->dec->width || fr->height != r->dec->height)
    return ab_fail(r->ctx, AB_ERR_UNSUPPORTED, "%s: frame %ld: size changes from %dx%d to %dx%d",
                   r->path, r->index, r->dec->width, r->dec->height, fr->width, fr->height);
  if (luma_plane_direct(fr->format)) {
    f->luma = fr->data[0];
    f->stride = fr->linesize[0];
    return AB_OK;
  }
  r->sws = sws_getCachedContext(r->sws, fr->width, fr->height, fr->format, fr->width, fr->height,
                                AV_PIX_FMT_GRAY8, SWS_POINT, NULL, NULL, NULL);
  if (!r->sws)
    return ab_fail(r->ctx, AB_ERR_UNSUPPORTED, "%s: cannot convert pixel format %s", r->path,
                   av_get_pix_fmt_name(fr->format));
  if (!r->gray) {
    r->gray_stride = (fr->width + 31) & ~31;
    if (!(r->gray = av_malloc((size_t)r->gray_stride * fr->height)))
      return ab_fail(r->ctx, AB_ERR_NOMEM, "%s: frame", r->path);
  }
  uint8_t *dst[1] = {r->gray};
  int dst_stride[1] = {r->gray_stride};
  sws_scale(r->sws, (const uint8_t *const *)fr->data, fr->linesize, 0, fr->height, dst, dst_stride);
  f->luma = r->gray;
  f->stride = r->gray_stride;
  return AB_OK;
}

static int frame_out(vid_reader *r, vid_frame *f) {
  int64_t pts = r->frame->best_effort_timestamp;
  if (pts == AV_NOPTS_VALUE)
    return ab_fail(r->ctx, AB_ERR_PARSE, "%s: frame %ld has no timestamp", r->path, r->index);
  if (r->start_pts == AV_NOPTS_VALUE) r->start_pts = pts;
  double t = (double)(pts - r->start_pts) * av_q2d(r->tb);
  if (!(t > r->last_t))
    return ab_fail(r->ctx, AB_ERR_PARSE, "%s: frame %ld: time %.6f s does not increase", r->path,
                   r->index, t);
  int status = to_gray(r, f);
  if (status) return status;
  f->t_s = t;
  f->index = r->index++;
  r->last_t = t;
  return 1;
}

/* After the last packet: a stream ending well before the stated duration
 * lost its tail (a copy cut short), and no frame at all is no video. */
static int check_end(vid_reader *r) {
  if (r->index == 0)
    return ab_fail(r->ctx, AB_ERR_PARSE, "%s: no decodable video frame (truncated or damaged)", r->path);
  double dur = vid_reader_duration(r), fps = vid_reader_fps(r);
  double frame_s = fps > 0 ? 1.0 / fps : 0.1;
  if (dur > 0 && r->last_t + 2.5 * frame_s < dur)
    return ab_fail(r->ctx, AB_ERR_PARSE,
                   "%s: truncated: the stream ends after frame %ld (t = %.3f s) but the container "
                   "says %.3f s",
                   r->path, r->index - 1, r->last_t, dur);
  return 0;
}

int vid_reader_next(vid_reader *r, vid_frame *f) {
  char msg[AV_ERROR_MAX_STRING_SIZE];
  for (;;) {
    int rc = avcodec_receive_frame(r->dec, r->frame);
    if (rc == 0) return frame_out(r, f);
    if (rc == AVERROR_EOF) return check_end(r);
    if (rc != AVERROR(EAGAIN))
      return ab_fail(r->ctx, AB_ERR_PARSE, "%s: frame %ld: cannot decode (%s)", r->path, r->index,
                     averr(rc, msg, sizeof msg));
    if (r->flushing) return check_end(r);
    rc = av_read_frame(r->fmt, r->pkt);
    if (rc == AVERROR_EOF) {
      r->flushing = 1;
      avcodec_send_packet(r->dec, NULL);
      continue;
    }
    if (rc < 0)
      return ab_fail(r->ctx, AB_ERR_PARSE, "%s: after frame %ld: damaged container (%s)", r->path,
                     r->index, averr(rc, msg, sizeof msg));
    if (r->pkt->stream_index == r->stream) {
      if (r->pkt->flags & AV_PKT_FLAG_CORRUPT) {
        av_packet_unref(r->pkt);
        return ab_fail(r->ctx, AB_ERR_PARSE, "%s: frame %ld: damaged (truncated) packet", r->path,
                       r->index);
      }
      rc = avcodec_send_packet(r->dec, r->pkt);
      if (rc < 0 && rc != AVERROR(EAGAIN)) {
        av_packet_unref(r->pkt);
        return ab_fail(r->ctx, AB_ERR_PARSE, "%s: frame %ld: cannot decode (%s)", r->path,
                       r->index, averr(rc, msg, sizeof msg));
      }
    }
    av_packet_unref(r->pkt);
  }
}

void vid_reader_destroy(vid_reader *r) {
  if (!r) return;
  avcodec_free_context(&r->dec);
  avformat_close_input(&r->fmt);
  av_packet_free(&r->pkt);
  av_frame_free(&r->frame);
  sws_freeContext(r->sws);
  av_free(r->gray);
  free(r->path);
  free(r);
}
