# The worker image of the README's Kubernetes example: `docker build -t your-registry/graviray .`
# The worker build (no chart library, no native SkiaSharp files), self-contained and single-file, so the runtime
# image needs only the .NET runtime's native dependencies. Textures travel beside the executable.
FROM mcr.microsoft.com/dotnet/sdk:10.0 AS build
WORKDIR /src
COPY . .
RUN dotnet publish src/GraviRayTrace.Cli -c Release -r linux-x64 --self-contained \
        -p:PublishSingleFile=true -p:GravirayCharts=false -p:DebugType=embedded -p:SatelliteResourceLanguages=en \
        -o /out \
    && rm -f /out/*.xml

FROM mcr.microsoft.com/dotnet/runtime-deps:10.0
COPY --from=build /out /opt/graviray
RUN ln -s /opt/graviray/graviray /usr/local/bin/graviray
# The images' unprivileged user: a worker should be able to write only the share's frame folders and control file.
USER app
WORKDIR /shared
CMD ["graviray", "--help"]
