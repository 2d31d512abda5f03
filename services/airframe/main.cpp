// heliflex-airframe: the DDS shell of the airframe model (see heliflex/dds/role_service.hpp).
#include "heliflex/config_cli.hpp"
#include "heliflex/dds/role_service.hpp"

int main(int argc, char** argv) {
  return heliflex::dds::run_role_service(heliflex::dds::Role::kAirframe, argc, argv,
                                         heliflex::add_config_tools);
}
