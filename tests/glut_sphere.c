/* The original GLUT's glutSolidSphere (glut_shapes.c, GLUT 3.7): a GLU
 * quadric with GLU_FILL and GLU_SMOOTH, then gluSphere. freeglut's builds a
 * mesh of its own, so the tests link this instead of libglut. */
#include <GL/gl.h>
#include <GL/glu.h>

static GLUquadricObj *quadObj;

void glutSolidSphere(GLdouble radius, GLint slices, GLint stacks)
{
   if (!quadObj)
      quadObj = gluNewQuadric();
   gluQuadricDrawStyle(quadObj, GLU_FILL);
   gluQuadricNormals(quadObj, GLU_SMOOTH);
   gluSphere(quadObj, radius, slices, stacks);
}

