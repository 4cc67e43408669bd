// Camera URIs: each scheme parses; malformed ones and bad options are refused by name.
#include <gtest/gtest.h>

#include <skytrack/camera/uri.hpp>

namespace skytrack::camera {
namespace {

TEST(CameraUri, EachSchemeParses) {
  struct Case {
    const char* uri;
    CameraKind kind;
    const char* body;
  };
  for (const Case& c : {Case{"v4l2:/dev/video2", CameraKind::v4l2, "/dev/video2"},
                        Case{"file:/data/a.avi", CameraKind::file, "/data/a.avi"},
                        Case{"file:img/%04d.jpg", CameraKind::file, "img/%04d.jpg"},
                        Case{"images:../shared/data/sequences/Car4/img", CameraKind::images,
                             "../shared/data/sequences/Car4/img"},
                        Case{"sim:", CameraKind::sim, ""},
                        Case{"sim:config/world.yaml", CameraKind::sim, "config/world.yaml"},
                        Case{"crop:images:/d/img", CameraKind::crop, "images:/d/img"},
                        Case{"crop:file:/v.mp4", CameraKind::crop, "file:/v.mp4"}}) {
    const auto u = parse_camera_uri(c.uri);
    ASSERT_TRUE(u) << c.uri << ": " << u.error().message();
    EXPECT_EQ(u->kind, c.kind) << c.uri;
    EXPECT_EQ(u->body, c.body) << c.uri;
    EXPECT_TRUE(u->query.empty()) << c.uri;
  }
}

TEST(CameraUri, QueryIsSplitAtTheLastQuestionMark) {
  const auto u = parse_camera_uri("crop:images:/d/img?width=320&height=200&loop=1");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->body, "images:/d/img");
  ASSERT_EQ(u->query.size(), 3U);
  EXPECT_EQ(u->query.at("width"), "320");
  const auto o = apply_query(*u, "crop:...", CameraOptions{});
  ASSERT_TRUE(o) << o.error().message();
  EXPECT_EQ(o->crop_width_px, 320);
  EXPECT_EQ(o->crop_height_px, 200);
  EXPECT_TRUE(o->loop);
}

TEST(CameraUri, OptionsApply) {
  const auto u = parse_camera_uri("sim:?pace=fast&fps=12.5&seed=77&timeout_ms=250&grey=1");
  ASSERT_TRUE(u);
  const auto o = apply_query(*u, "sim:", CameraOptions{});
  ASSERT_TRUE(o) << o.error().message();
  EXPECT_EQ(o->pacing, Pacing::fast);
  EXPECT_DOUBLE_EQ(o->fps, 12.5);
  ASSERT_TRUE(o->sim_seed.has_value());
  EXPECT_EQ(*o->sim_seed, 77U);
  EXPECT_EQ(o->timeout_ms, 250);
  EXPECT_TRUE(o->grey);
}

TEST(CameraUri, MalformedUrisAreRefusedWithTheCause) {
  struct Case {
    const char* uri;
    CameraErrc code;
    const char* names;  // a word the detail must contain
  };
  for (const Case& c :
       {Case{"", CameraErrc::bad_uri, "empty"}, Case{"/dev/video0", CameraErrc::bad_uri, "SCHEME"},
        Case{":x", CameraErrc::bad_uri, "SCHEME"},
        Case{"rtsp://cam/stream", CameraErrc::unknown_scheme, "rtsp"},
        Case{"webcam:0", CameraErrc::unknown_scheme, "webcam"}, Case{"file:", CameraErrc::bad_uri, "path"},
        Case{"images:", CameraErrc::bad_uri, "folder"}, Case{"v4l2:", CameraErrc::bad_uri, "device"},
        Case{"crop:", CameraErrc::bad_uri, "source"},
        Case{"crop:sim:", CameraErrc::bad_uri, "file: or images:"},
        Case{"crop:ftp:x", CameraErrc::unknown_scheme, "ftp"},
        Case{"images:/d?fps", CameraErrc::bad_uri, "KEY=VALUE"},
        Case{"images:/d?fps=1&fps=2", CameraErrc::bad_uri, "twice"}}) {
    const auto u = parse_camera_uri(c.uri);
    ASSERT_FALSE(u) << c.uri;
    EXPECT_EQ(u.error().code, c.code) << c.uri << ": " << u.error().message();
    EXPECT_EQ(u.error().uri, c.uri);
    EXPECT_NE(u.error().detail.find(c.names), std::string::npos) << u.error().message();
  }
}

TEST(CameraUri, CropDimensionsAreBoundedLikeASimCamera) {
  // Every kept frame is the crop window's size: 8192 x 8192 is 192 MiB a frame.
  for (const char* uri : {"crop:images:/d?width=8192", "crop:images:/d?height=4097"}) {
    const auto u = parse_camera_uri(uri);
    ASSERT_TRUE(u) << u.error().message();
    const auto o = apply_query(*u, uri, CameraOptions{});
    ASSERT_FALSE(o) << uri << " was accepted";
    EXPECT_NE(o.error().detail.find("must be an integer in [16, 4096]"), std::string::npos) << o.error().message();
  }
  const char* square = "crop:images:/d?width=4096&height=4096";
  const auto u = parse_camera_uri(square);
  ASSERT_TRUE(u) << u.error().message();
  const auto o = apply_query(*u, square, CameraOptions{});
  ASSERT_FALSE(o);
  EXPECT_EQ(o.error().detail, "width x height = 16777216 pixels, more than the limit of 12582912");
  const char* fits = "crop:images:/d?width=4096&height=3072";
  const auto f = parse_camera_uri(fits);
  ASSERT_TRUE(f) << f.error().message();
  EXPECT_TRUE(apply_query(*f, fits, CameraOptions{}));
}

TEST(CameraUri, BadOptionsAreRefusedByName) {
  for (const char* uri :
       {"images:/d?zoom=2", "file:/a.avi?width=100", "sim:?loop=1", "v4l2:/dev/video0?seed=1",
        "images:/d?fps=0", "images:/d?fps=abc", "sim:?seed=-3", "images:/d?pace=slow",
        "crop:images:/d?width=4", "crop:images:/d?source_hfov_deg=200", "images:/d?timeout_ms=0",
        "images:/d?loop=maybe"}) {
    const auto u = parse_camera_uri(uri);
    ASSERT_TRUE(u) << uri;
    const auto o = apply_query(*u, uri, CameraOptions{});
    ASSERT_FALSE(o) << uri << " was accepted";
    EXPECT_EQ(o.error().code, CameraErrc::bad_uri);
    const std::string key = u->query.begin()->first;
    EXPECT_NE(o.error().detail.find(key), std::string::npos) << o.error().message();
  }
}

TEST(CameraUri, ErrorMessageNamesUriAndCause) {
  const skytrack::camera::CameraError e{CameraErrc::missing_source, "file:/x.avi", "/x.avi does not exist"};
  EXPECT_EQ(e.message(), "camera 'file:/x.avi': missing source: /x.avi does not exist");
}

}  // namespace
}  // namespace skytrack::camera
