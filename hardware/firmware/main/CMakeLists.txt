idf_component_register(
    SRCS "main.c" "../core/wc_protocol.c" "../core/wc_sampler.c"
    INCLUDE_DIRS "../core"
    REQUIRES driver esp_timer bootloader_support
)
