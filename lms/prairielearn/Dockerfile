# PrairieLearn's external grader for scenetree exercises. Build it from the
# project's top folder and push it where PrairieLearn pulls images from:
#
#   docker build -f lms/prairielearn/Dockerfile -t YOURNAME/scenetree-grader .
#   docker push YOURNAME/scenetree-grader
#
# A question's info.json: "externalGradingOptions": {"enabled": true,
# "image": "YOURNAME/scenetree-grader", "entrypoint":
# "/usr/local/bin/scenetree-pl-entrypoint", "timeout": 30}; its tests/exercise
# names the exercise. docs/grading.md, "PrairieLearn".

# The build: Debian's compiler and libraries, a Release build of the command.
FROM debian:bookworm-slim AS build
RUN apt-get update \
 && apt-get install -y --no-install-recommends build-essential cmake ninja-build pkg-config \
      libcairo2-dev libpango1.0-dev nlohmann-json3-dev libcli11-dev \
 && rm -rf /var/lib/apt/lists/*
COPY CMakeLists.txt VERSION LICENSE /src/
COPY cmake /src/cmake
COPY lib /src/lib
COPY viewer /src/viewer
COPY exercises /src/exercises
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DSCENETREE_BUILD_TESTS=OFF -DSCENETREE_BUILD_BENCH=OFF \
 && cmake --build /build --target scenetree \
 && /build/viewer/scenetree --version

# The grader: the runtime libraries (Cairo, Pango, the DejaVu fonts), the
# command (its exercises are compiled in) and the entrypoint.
FROM debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends libcairo2 libpango-1.0-0 libpangocairo-1.0-0 \
      libpangoft2-1.0-0 fonts-dejavu-core \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /build/viewer/scenetree /usr/local/bin/scenetree
COPY lms/prairielearn/entrypoint.sh /usr/local/bin/scenetree-pl-entrypoint
RUN chmod 755 /usr/local/bin/scenetree-pl-entrypoint && scenetree exercise solve KD1 -o /dev/null
CMD ["/usr/local/bin/scenetree-pl-entrypoint"]
