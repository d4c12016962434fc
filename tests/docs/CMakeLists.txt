# The docs test (label `docs`): every ```sh / ```bash block of README.md and docs/*.md runs
# verbatim, in order, in a scratch directory per file (run_doc_blocks.sh says what that
# directory holds and how a block is marked to be skipped). One CTest test per file, named
# docs.<file>, so a failure names the page; the runner's own behaviour is tested on the
# fixtures beside it.
find_program(MESHCOLORS_BASH bash REQUIRED)
set(_mc_runner ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_blocks.sh)
set(_mc_bin $<TARGET_FILE_DIR:meshcolors>)

file(GLOB _mc_doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
foreach(page ${PROJECT_SOURCE_DIR}/README.md ${_mc_doc_pages})
    get_filename_component(_mc_page_name ${page} NAME_WE)
    add_test(NAME docs.${_mc_page_name}
             COMMAND ${MESHCOLORS_BASH} ${_mc_runner} ${page} --bin ${_mc_bin}
                     --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(docs.${_mc_page_name} PROPERTIES LABELS docs TIMEOUT 300)
endforeach()

# The runner itself: it passes what should pass, fails a failing block naming the file,
# the block's line and its first line, and refuses a misspelt docs-test comment and a
# prompt line hidden in a block that does not run.
set(_mc_fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
function(_mc_runner_test name fixture expected)
    add_test(NAME docs.runner.${name}
             COMMAND ${MESHCOLORS_BASH} ${_mc_runner} ${_mc_fixtures}/${fixture} --bin ${_mc_bin}
                     --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(docs.runner.${name} PROPERTIES LABELS docs
        PASS_REGULAR_EXPRESSION "${expected}")
endfunction()
_mc_runner_test(passes pass.md "pass.md: 5 blocks run, 1 skipped")
_mc_runner_test(reports_a_failing_block fail.md
    "fail.md:10: block failed \\(exit 1, expected 0\\): echo first-line-of-the-failing-block")
_mc_runner_test(refuses_unknown_comments typo.md "typo.md:4: unknown docs-test comment")
_mc_runner_test(refuses_prompts_in_other_blocks prompt.md
    "prompt.md:4: a shell prompt in a block that is not sh/bash")
_mc_runner_test(reports_wrong_output output.md
    "output.md:3: block's stdout differs from the output block after it")

# Links and images of README.md and docs/*.md resolve, and nothing cites a design document
# outside the repository (check_references.sh).
add_test(NAME docs.references
         COMMAND ${MESHCOLORS_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_references.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.references PROPERTIES LABELS docs)
