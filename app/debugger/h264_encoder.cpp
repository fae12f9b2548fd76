#include "app/debugger/h264_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "core/output_path.h"
#include "sim/error.h"

namespace toponav::app {

namespace {

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

struct H264Encoder::State {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int width = 0, height = 0;
  bool header = false, finished = false;

  ~State() {
    if (sws) sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

H264Encoder::H264Encoder(const std::filesystem::path& file, int width, int height, double fps, const H264Settings& settings,
                         const std::filesystem::path& name)
    : s_(std::make_unique<State>()), file_(name.empty() ? file : name) {
  const auto fail = [&](const std::string& what) { return sim::Error(file_.string(), what); };
  s_->width = width & ~1;
  s_->height = height & ~1;
  if (s_->width < 2 || s_->height < 2 || !(fps > 0.0) || fps > 1000.0)
    throw fail("cannot encode " + std::to_string(width) + "x" + std::to_string(height) + " frames at " + std::to_string(fps) + " fps");
  av_log_set_level(AV_LOG_ERROR);  // not libx264's statistics on stderr after every video
  int rc = avformat_alloc_output_context2(&s_->format, nullptr, "mp4", file.c_str());
  if (rc < 0 || !s_->format) throw fail("cannot make an MP4: " + av_error(rc));
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw fail("this FFmpeg has no libx264 encoder (Debian's libavcodec59 has)");
  s_->stream = avformat_new_stream(s_->format, nullptr);
  s_->codec = avcodec_alloc_context3(codec);
  if (!s_->stream || !s_->codec) throw fail("out of memory opening the encoder");
  AVCodecContext* c = s_->codec;
  c->width = s_->width;
  c->height = s_->height;
  c->framerate = av_d2q(fps, 1 << 20);
  c->time_base = av_inv_q(c->framerate);
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->thread_count = settings.threads;
  if (s_->format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if ((rc = av_opt_set(c->priv_data, "preset", settings.preset.c_str(), 0)) < 0)
    throw fail("x264 preset '" + settings.preset + "': " + av_error(rc));
  av_opt_set(c->priv_data, "crf", std::to_string(settings.crf).c_str(), 0);
  if ((rc = avcodec_open2(c, codec, nullptr)) < 0) throw fail("cannot open the H.264 encoder: " + av_error(rc));
  if ((rc = avcodec_parameters_from_context(s_->stream->codecpar, c)) < 0) throw fail(av_error(rc));
  s_->stream->time_base = c->time_base;
  s_->stream->avg_frame_rate = c->framerate;  // players and OpenCV read the rate from the stream
  s_->stream->r_frame_rate = c->framerate;
  // the mark by which a later run knows the file is toponav's to replace (core/output_path.h)
  av_dict_set(&s_->format->metadata, "comment", toponav::kVideoComment, 0);
  if ((rc = avio_open(&s_->format->pb, file.c_str(), AVIO_FLAG_WRITE)) < 0) throw fail("cannot write: " + av_error(rc));
  if ((rc = avformat_write_header(s_->format, nullptr)) < 0) throw fail("cannot write the MP4 header: " + av_error(rc));
  s_->header = true;
  s_->frame = av_frame_alloc();
  s_->packet = av_packet_alloc();
  if (!s_->frame || !s_->packet) throw fail("out of memory opening the encoder");
  s_->frame->format = c->pix_fmt;
  s_->frame->width = c->width;
  s_->frame->height = c->height;
  if ((rc = av_frame_get_buffer(s_->frame, 0)) < 0) throw fail(av_error(rc));
  s_->sws = sws_getContext(s_->width, s_->height, AV_PIX_FMT_BGR24, s_->width, s_->height, AV_PIX_FMT_YUV420P,
                           SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!s_->sws) throw fail("cannot convert BGR frames to YUV 4:2:0");
}

H264Encoder::~H264Encoder() = default;

namespace {

/// Sends `frame` (null: flush) and writes every packet the encoder gives back.
void encode(AVCodecContext* c, AVFormatContext* format, AVStream* stream, AVPacket* packet, const AVFrame* frame,
            const std::filesystem::path& file) {
  int rc = avcodec_send_frame(c, frame);
  if (rc < 0) throw sim::Error(file.string(), "video encoding failed: " + av_error(rc));
  for (;;) {
    rc = avcodec_receive_packet(c, packet);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
    if (rc < 0) throw sim::Error(file.string(), "video encoding failed: " + av_error(rc));
    if (packet->duration <= 0) packet->duration = 1;  // one frame: else the last one has no length and players drop it
    av_packet_rescale_ts(packet, c->time_base, stream->time_base);
    packet->stream_index = stream->index;
    rc = av_interleaved_write_frame(format, packet);  // takes the packet's data
    if (rc < 0) throw sim::Error(file.string(), "cannot write the video: " + av_error(rc));
  }
}

}  // namespace

void H264Encoder::write(const uint8_t* bgr, size_t stride) {
  if (s_->finished) throw sim::Error(file_.string(), "a frame after the video was finished");
  const int rc = av_frame_make_writable(s_->frame);
  if (rc < 0) throw sim::Error(file_.string(), av_error(rc));
  const uint8_t* src[1] = {bgr};
  const int src_stride[1] = {static_cast<int>(stride)};
  sws_scale(s_->sws, src, src_stride, 0, s_->height, s_->frame->data, s_->frame->linesize);
  s_->frame->pts = frames_++;
  encode(s_->codec, s_->format, s_->stream, s_->packet, s_->frame, file_);
}

void H264Encoder::finish() {
  if (s_->finished) return;
  s_->finished = true;
  encode(s_->codec, s_->format, s_->stream, s_->packet, nullptr, file_);
  int rc = av_write_trailer(s_->format);
  if (rc < 0) throw sim::Error(file_.string(), "cannot finish the MP4: " + av_error(rc));
  rc = avio_closep(&s_->format->pb);
  if (rc < 0) throw sim::Error(file_.string(), "cannot write the video: " + av_error(rc));
}

}  // namespace toponav::app
