fn main() -> std::process::ExitCode {
    vkray::cli::main()
}
