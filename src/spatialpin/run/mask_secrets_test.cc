#include "spatialpin/run/mask_secrets.h"

#include <gtest/gtest.h>

namespace spatialpin {
namespace {

TEST(MaskSecrets, MasksSecretNamedKeysAndUrlCredentialsAtAnyDepth) {
  const nlohmann::json in = {{"depth", "onnx:d.onnx"},
                             {"api_key", "sk-123"},
                             {"nested", {{"Auth-Token", "t"}, {"db_password", 5}, {"timeout_s", 3}}},
                             {"list", {{{"client_secret", "s"}}, "http://user:pw@host:8000/v1"}},
                             {"url", "https://example.com/v1?x=1"}};
  const nlohmann::json out = MaskSecrets(in);
  EXPECT_EQ(out["depth"], "onnx:d.onnx");
  EXPECT_EQ(out["api_key"], "***");
  EXPECT_EQ(out["nested"]["Auth-Token"], "***");
  EXPECT_EQ(out["nested"]["db_password"], "***");
  EXPECT_EQ(out["nested"]["timeout_s"], 3);
  EXPECT_EQ(out["list"][0]["client_secret"], "***");
  EXPECT_EQ(out["list"][1], "http://***@host:8000/v1");
  EXPECT_EQ(out["url"], "https://example.com/v1?x=1");
  EXPECT_EQ(out.dump().find("sk-123"), std::string::npos);
}

}  // namespace
}  // namespace spatialpin
