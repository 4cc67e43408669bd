// The RTSP transport: gst-rtsp-server serves one shared media (every viewer sees the same encoder) built from
// the same encoder branch as the UDP stream. The media's appsrc exists only while at least one viewer plays;
// the worker pushes into it then and counts frames as "no viewer" otherwise.
#include <gst/rtsp-server/rtsp-server.h>

#include <atomic>
#include <mutex>
#include <vector>

#include "stream_impl.hpp"

namespace skytrack::video {

struct RtspServer::State {
  VideoStream::Impl* stream = nullptr;
  GMainContext* context = nullptr;
  GMainLoop* loop = nullptr;
  GstRTSPServer* server = nullptr;
  guint source_id = 0;
  std::atomic<std::uint64_t> sessions{0};
  std::mutex media_mutex;
  std::vector<GstRTSPMedia*> medias;  // a reference each, so the destructor can stop their pipelines
  std::jthread thread;

  static void on_media_configure(GstRTSPMediaFactory*, GstRTSPMedia* media, gpointer self) {
    auto& st = *static_cast<State*>(self);
    GstElement* bin = gst_rtsp_media_get_element(media);
    st.stream->watch_encoder(bin);
    if (GstElement* src = gst_bin_get_by_name_recurse_up(GST_BIN(bin), "src"); src != nullptr) {
      st.stream->set_appsrc(src);
      gst_object_unref(src);
    }
    gst_object_unref(bin);
    {
      std::lock_guard lock{st.media_mutex};
      st.medias.push_back(GST_RTSP_MEDIA(g_object_ref(media)));
    }
    g_signal_connect(media, "unprepared", G_CALLBACK(+[](GstRTSPMedia*, gpointer s) {
                       static_cast<State*>(s)->stream->set_appsrc(nullptr);
                     }),
                     self);
  }
  static void on_client(GstRTSPServer*, GstRTSPClient* client, gpointer self) {
    auto& st = *static_cast<State*>(self);
    ++st.sessions;
    g_signal_connect(client, "closed", G_CALLBACK(+[](GstRTSPClient*, gpointer s) {
                       --static_cast<State*>(s)->sessions;
                     }),
                     self);
  }
};

RtspServer::RtspServer(std::unique_ptr<State> state) : state_{std::move(state)} {}

expected<std::unique_ptr<RtspServer>, std::string> RtspServer::start(VideoStream::Impl& stream) {
  const auto& c = stream.config;
  auto st = std::make_unique<State>();
  st->stream = &stream;
  st->context = g_main_context_new();
  st->loop = g_main_loop_new(st->context, FALSE);
  st->server = gst_rtsp_server_new();
  gst_rtsp_server_set_address(st->server, c.rtsp_address.c_str());
  gst_rtsp_server_set_service(st->server, std::to_string(c.rtsp_port).c_str());
  GstRTSPSessionPool* pool = gst_rtsp_server_get_session_pool(st->server);
  gst_rtsp_session_pool_set_max_sessions(pool, static_cast<guint>(c.rtsp_max_clients));
  g_object_unref(pool);

  GstRTSPMediaFactory* factory = gst_rtsp_media_factory_new();
  gst_rtsp_media_factory_set_launch(factory, ("( " + encoder_description(c, stream.size) + " )").c_str());
  gst_rtsp_media_factory_set_shared(factory, TRUE);
  g_signal_connect(factory, "media-configure", G_CALLBACK(&State::on_media_configure), st.get());
  GstRTSPMountPoints* mounts = gst_rtsp_server_get_mount_points(st->server);
  gst_rtsp_mount_points_add_factory(mounts, c.rtsp_path.c_str(), factory);  // takes the factory
  g_object_unref(mounts);
  g_signal_connect(st->server, "client-connected", G_CALLBACK(&State::on_client), st.get());

  GError* err = nullptr;
  GSource* source = gst_rtsp_server_create_source(st->server, nullptr, &err);
  if (source == nullptr) {
    std::string why = err != nullptr ? err->message : "unknown error";
    if (err != nullptr) g_error_free(err);
    return unexpected("cannot serve RTSP on " + c.rtsp_address + ":" + std::to_string(c.rtsp_port) + ": " + why);
  }
  st->source_id = g_source_attach(source, st->context);
  g_source_unref(source);
  State* raw = st.get();
  st->thread = std::jthread{[raw] {
    g_main_context_push_thread_default(raw->context);
    g_main_loop_run(raw->loop);
    g_main_context_pop_thread_default(raw->context);
  }};
  return std::unique_ptr<RtspServer>{new RtspServer{std::move(st)}};
}

RtspServer::~RtspServer() {
  auto& st = *state_;
  // Nothing may call back into us once we are gone: close the viewers (their "closed" signals fire now), then
  // stop each media's pipeline (its encoder probe points at the stream) before the loop and the server go.
  if (st.server != nullptr) {
    gst_rtsp_server_client_filter(
        st.server, [](GstRTSPServer*, GstRTSPClient*, gpointer) { return GST_RTSP_FILTER_REMOVE; }, nullptr);
  }
  {
    std::lock_guard lock{st.media_mutex};
    for (GstRTSPMedia* media : st.medias) {
      g_signal_handlers_disconnect_by_data(media, &st);
      gst_rtsp_media_unprepare(media);
      if (GstElement* bin = gst_rtsp_media_get_element(media); bin != nullptr) {
        gst_element_set_state(bin, GST_STATE_NULL);
        gst_object_unref(bin);
      }
      g_object_unref(media);
    }
    st.medias.clear();
  }
  if (st.loop != nullptr) {
    g_main_loop_quit(st.loop);
    if (st.thread.joinable()) st.thread.join();
  }
  if (st.server != nullptr) {
    // Close the viewers' sessions and the listening socket before the stream they push into goes.
    GstRTSPSessionPool* pool = gst_rtsp_server_get_session_pool(st.server);
    gst_rtsp_session_pool_cleanup(pool);
    g_object_unref(pool);
    if (GSource* s = g_main_context_find_source_by_id(st.context, st.source_id); s != nullptr) g_source_destroy(s);
    g_object_unref(st.server);
  }
  st.stream->set_appsrc(nullptr);
  if (st.loop != nullptr) g_main_loop_unref(st.loop);
  if (st.context != nullptr) g_main_context_unref(st.context);
}

std::uint64_t RtspServer::sessions() const { return state_->sessions.load(); }

}  // namespace skytrack::video
