/* The second copy of the render kernels: rt_render.c, rt_shade.c, rt_light.c, rt_camera.c and
 * rt_sampler.c compiled again with -march=x86-64-v3 (AVX2, FMA, BMI2), each by a wrapper in this
 * folder that includes this header first. It renames every external symbol those files define
 * (name → name_v3), so both copies link into one library and a v3 function only ever calls v3
 * functions; rt_renderer_render (baseline) hands a render to rt_renderer_render_v3 when the
 * renderer chose these kernels (rt_isa.c). Floating-point contraction is off in both copies
 * (-ffp-contract=off: no FMA is fused from a multiply and an add), so they compute the same
 * bytes; raytrace.test_lockstep compares them. A function added to those files with external
 * linkage must be added here too (else the link fails with a duplicate symbol). Not a public
 * header. */
#ifndef MR_RT_V3_H
#define MR_RT_V3_H

#define RT_ISA_V3 1

/* rt_render.c */
#define rt_film_fini rt_film_fini_v3
#define rt_film_init rt_film_init_v3
#define rt_ray_logs_free rt_ray_logs_free_v3
#define rt_renderer_bench_bare rt_renderer_bench_bare_v3
#define rt_renderer_bench_replay rt_renderer_bench_replay_v3
#define rt_renderer_record_rays rt_renderer_record_rays_v3
#define rt_renderer_render rt_renderer_render_v3
/* rt_shade.c */
#define rt_bsdf_eval_pbr rt_bsdf_eval_pbr_v3
#define rt_bsdf_sample rt_bsdf_sample_v3
#define rt_glint_actor rt_glint_actor_v3
#define rt_glint_eval rt_glint_eval_v3
#define rt_glint_item rt_glint_item_v3
#define rt_glint_light rt_glint_light_v3
#define rt_quad_alpha rt_quad_alpha_v3
#define rt_quad_filter rt_quad_filter_v3
#define rt_quad_uv rt_quad_uv_v3
#define rt_surface_eval rt_surface_eval_v3
#define rt_texel rt_texel_v3
/* rt_light.c */
#define rt_env_eval_cell rt_env_eval_cell_v3
#define rt_env_eval_pdf rt_env_eval_pdf_v3
#define rt_env_pdf rt_env_pdf_v3
#define rt_env_sample rt_env_sample_v3
#define rt_env_set_rotation rt_env_set_rotation_v3
#define rt_lights_create rt_lights_create_v3
#define rt_lights_destroy rt_lights_destroy_v3
#define rt_rot_y rt_rot_y_v3
/* rt_camera.c */
#define rt_camera_ray rt_camera_ray_v3
#define rt_camera_rays rt_camera_rays_v3
/* rt_sampler.c */
#define rt_dim_seeds rt_dim_seeds_v3
#define rt_sampler_1d rt_sampler_1d_v3
#define rt_sampler_pixel rt_sampler_pixel_v3
#define rt_sampler_start rt_sampler_start_v3
#define rt_sobol1_rev_table rt_sobol1_rev_table_v3

#endif
