// The CTest fixture of the report's tests: makes the processed surveys (processed_surveys.h)
// once, fresh, in the folder given.
#include <exception>
#include <iostream>

#include "tests/reports/processed_surveys.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_processed_surveys DIR\n";
    return 1;
  }
  try {
    trackride::test::MakeProcessedSurveys(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
  std::cout << "made the processed surveys in " << argv[1] << '\n';
  return 0;
}
