# Unit tests of server/: one file per header.
parapath_test(metrics_test.cc LIBS parapath_metrics)
parapath_test(metrics_http_test.cc LIBS parapath_metrics)
parapath_test(lru_store_test.cc LIBS parapath_core absl::strings GTest::gmock)
