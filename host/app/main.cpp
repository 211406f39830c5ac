#include "app/cli.h"

int main(int argc, char** argv) { return clshade::run_cli(argc, argv); }
