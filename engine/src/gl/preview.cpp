#include <tangent/preview.hpp>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>

namespace tangent {

PreviewStats draw_three_spheres_preview(const PreviewDesc& d) {
    static Mesh sphere;
    static int cached_segments = -1, cached_rings = -1;
    if (cached_segments != d.sphere_segments || cached_rings != d.sphere_rings) {
        sphere = make_uv_sphere(1.0f, d.sphere_segments, d.sphere_rings);
        cached_segments = d.sphere_segments;
        cached_rings = d.sphere_rings;
    }
    glViewport(0, 0, d.width, d.height);
    glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_CULL_FACE);
    glShadeModel(GL_SMOOTH);

    const float aspect = float(d.width) / float(std::max(d.height, 1));
    const glm::mat4 proj = glm::perspective(glm::radians(35.0f), aspect, 0.1f, 100.0f);
    const glm::mat4 view = glm::lookAt(glm::vec3(0, 0, 9), glm::vec3(0), glm::vec3(0, 1, 0));
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(glm::value_ptr(proj));
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(glm::value_ptr(view));

    // Light position goes through the modelview at glLightfv time: set it with the view loaded.
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    const glm::vec4 lp(d.light_position, 1.0f);
    const glm::vec4 zero(0, 0, 0, 1);
    const glm::vec4 lc(d.light_color, 1.0f);
    glLightfv(GL_LIGHT0, GL_POSITION, glm::value_ptr(lp));
    glLightfv(GL_LIGHT0, GL_AMBIENT, glm::value_ptr(zero));
    glLightfv(GL_LIGHT0, GL_DIFFUSE, glm::value_ptr(d.draw_diffuse ? lc : zero));
    glLightfv(GL_LIGHT0, GL_SPECULAR, glm::value_ptr(lc));
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(zero));
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);

    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, sphere.positions.data());
    glNormalPointer(GL_FLOAT, 0, sphere.normals.data());

    PreviewStats stats;
    for (int i = 0; i < 3; ++i) {
        // Fig. 5: plain; + bump; + bump and specular. Without the bump tiers only the last differs.
        const bool specular = d.draw_specular && i == 2;
        const glm::vec4 diff(d.diffuse, 1.0f);
        const glm::vec4 spec = specular ? glm::vec4(d.specular, 1.0f) : glm::vec4(0, 0, 0, 1);
        glMaterialfv(GL_FRONT, GL_AMBIENT, glm::value_ptr(zero));
        glMaterialfv(GL_FRONT, GL_DIFFUSE, glm::value_ptr(diff));
        glMaterialfv(GL_FRONT, GL_SPECULAR, glm::value_ptr(spec));
        glMaterialf(GL_FRONT, GL_SHININESS, std::clamp(d.shininess, 0.0f, 128.0f));
        glPushMatrix();
        glTranslatef(float(i - 1) * 2.5f, 0.0f, 0.0f);
        glDrawElements(GL_TRIANGLES, GLsizei(sphere.indices.size()), GL_UNSIGNED_INT,
                       sphere.indices.data());
        glPopMatrix();
        ++stats.draw_calls;
        stats.vertices += int(sphere.vertex_count());
    }
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisable(GL_LIGHTING);
    return stats;
}

}  // namespace tangent
