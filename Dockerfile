# The worker image of the Kubernetes example in docs/farm.md, for amd64 and arm64:
#   docker buildx build --platform linux/amd64,linux/arm64 -t your-registry/graviray --push .
#   docker build -t your-registry/graviray .          (the builder's own architecture)
# The worker build (no chart library, no native SkiaSharp files), self-contained and single-file, so the runtime
# image needs only the .NET runtime's native dependencies. Textures travel beside the executable. The SDK stage runs
# on the builder's own platform and publishes for the target's (no emulation needed to compile).
FROM --platform=$BUILDPLATFORM mcr.microsoft.com/dotnet/sdk:10.0 AS build
ARG TARGETARCH
WORKDIR /src
COPY . .
RUN case "$TARGETARCH" in arm64) rid=linux-arm64 ;; amd64|"") rid=linux-x64 ;; *) echo "unsupported architecture $TARGETARCH" >&2; exit 1 ;; esac \
    && dotnet publish src/GraviRayTrace.Cli -c Release -r "$rid" --self-contained \
        -p:PublishSingleFile=true -p:GravirayCharts=false -p:DebugType=embedded -p:SatelliteResourceLanguages=en \
        -o /out \
    && rm -f /out/*.xml \
    && cp LICENSE THIRD-PARTY-NOTICES.md /out/ && mkdir /out/licenses && cp licenses/* textures/catalogue/LICENSE-d3-celestial.txt /out/licenses/

FROM mcr.microsoft.com/dotnet/runtime-deps:10.0
COPY --from=build /out /opt/graviray
RUN ln -s /opt/graviray/graviray /usr/local/bin/graviray
# The images' unprivileged user: a worker should be able to write only the share's frame folders and control file.
USER app
WORKDIR /shared
CMD ["graviray", "--help"]
