// The one Catch2 main of every otl test binary (the packaged Catch2WithMain is an x86-64
// archive that breaks cross links).  Installs the POSIX assert hook first, so a failed
// OTL_ASSERT prints file:line and aborts the test instead of trapping silently.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "otl/posix/port.hpp"

int main(int argc, char* argv[]) {
  otl::posix::install();
  return Catch::Session().run(argc, argv);
}
