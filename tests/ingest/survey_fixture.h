// Writes small survey runs into temporary folders for the ingest tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace trackride::ingest::testing {

inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("trackride_ingest_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline const char* kSurveyHeader =
    "[survey]\n"
    "colliery = \"Ellington\"\n"
    "road = \"Main arterial road\"\n"
    "date = 1983-10-04\n"
    "gauge_m = 0.762\n"
    "bed = \"concrete\"\n\n";

// A survey folder holding survey.toml (header + `channels`) and the given data files.
inline std::filesystem::path MakeSurvey(const std::string& name, const std::string& channels,
                                        const std::map<std::string, std::string>& files) {
  const auto dir = FreshDir(name);
  WriteText(dir / "survey.toml", std::string(kSurveyHeader) + channels);
  for (const auto& [file, text] : files) WriteText(dir / file, text);
  return dir;
}

}  // namespace trackride::ingest::testing
