# An image for tools/cluster/k8s_indexed_job.yaml: Debian 12, clshade's
# packages (tools/install_deps.sh, without the Slurm of the cluster test), the
# Release build in /clshade/build.
#   docker build -f tools/cluster/Dockerfile -t registry.example.com/clshade:latest .
# from a clean checkout (build folders in the context would be copied too).
FROM debian:12
COPY . /clshade
WORKDIR /clshade
RUN CLSHADE_INSTALL_SLURM=0 tools/install_deps.sh && cmake -S . -B build -DCLSHADE_TESTS=OFF && cmake --build build -j"$(nproc)" \
    && rm -rf /var/lib/apt/lists/*
